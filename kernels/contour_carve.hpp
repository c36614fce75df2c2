// Beam carving against a silhouette's boundary segments, Image-Based Visual Hulls' way (Matusik et
// al., SIGGRAPH 2000): the scalar reference, the specification its variants must match.
//
// Why. The lattice kernel (kernels/carve.hpp) tests up to 600 points along every beam in every
// view. A beam's centre line and the camera centre span one plane; the beam's points in front of
// the camera project onto one half-line of that plane's image, which crosses the silhouette's
// boundary only at a few places. Those crossings, lifted back onto the beam, are its intervals'
// ends: exact for the boundary given, with no lattice, no bisection, and no rounding to pixels.
//
// Geometry, in the view's camera frame. A beam is c(s) = base + s * d (kernels::BeamInCamera; d a
// unit column of the rotation). Let w = base - (base . d) d, its part across d. Every point of the
// beam has that same part across d, so the beam is seen from the camera centre as the half-plane
// {alpha d + beta w : beta > 0}. A ray q = (x, y, 1) (normalised image coordinates) lies in the
// plane when n . q = 0 with n = base x d, and in the beam's half of it when q . w > 0; the beam
// point on it is then at depth lambda = (w . w) / (q . w) (q's z is 1) and
// s = lambda (q . d) - base . d.
//
// The boundary is a set of straight segments in normalised coordinates whose union is a union of
// closed curves (every vertex meets an even number of them), with `infinity_inside` telling what
// lies beyond them all (0: outside, the silhouette; 1: inside, the silhouette with everything off
// the image, outside_image = keep). Along the beam's front half, from where its projection leaves
// for infinity (depth 0) to its vanishing point, the state starts as infinity_inside and toggles at
// each crossing. A segment (p0, p1) crosses when (n . p0 > 0) != (n . p1 > 0): a half-open rule, so
// a crossing exactly at a shared vertex is counted consistently by the segments meeting there.
// Finally the view's intervals keep only depth > min_depth and are intersected with the beam's
// current ones, exactly as in the lattice kernel (paper mode: one interval from the first inside
// point to the last one).
//
// Culling. Only segments whose angular range around d contains the beam's angle can cross it. The
// caller bins segments by that angle (a pencil of half-planes around d, shared by every beam of a
// stack) and passes each beam the candidates of its bin; the bins only cull, so any conservative
// binning gives the same answer.
#pragma once

#include "kernels/carve.hpp"

namespace beamgrasp::kernels {

// One view's boundary as the beams of one stack (one axis) see it. Plain arrays, owned by the caller.
struct ContourPencil {
  ProjectionCamera camera;  // R and t are used (the lens is already undone in the segments)
  int axis;                 // the stack's world axis
  double d[3];              // the axis in the camera frame (the rotation's column `axis`)
  double e1[3], e2[3];      // orthonormal, across d: the pencil's angle is measured in their plane
  // Segment k runs from (x0[k], y0[k]) to (x1[k], y1[k]), normalised coordinates.
  const double *x0, *y0, *x1, *y1;
  int segments;
  // Bins of pencil_angle: bin i covers [angle_lo + i / angle_scale, angle_lo + (i + 1) / angle_scale);
  // its candidate segments are bin_segment[bin_first[i] .. bin_first[i + 1]). `always` lists the
  // segments every beam tests (those through the vanishing direction, with no angular range).
  int bins;
  double angle_lo, angle_scale;
  const int* bin_first;     // bins + 1 entries
  const int* bin_segment;
  const int* always;
  int always_count;
  int infinity_inside;      // 1: beyond every segment is inside (outside_image = keep)
  double min_depth;         // mm
};

// The pencil angle of the vector a e1 + b e2: a "diamond angle" in (-2, 2], monotonic in the true
// angle from e1 (0 along e1, +-2 opposite it), one division instead of atan2. Opposite vectors
// differ by exactly 2, so an arc under half a turn spans under 2.
inline double pencil_angle(double a, double b) {
  const double m = (a < 0 ? -a : a) + (b < 0 ? -b : b);
  if (!(m > 0)) return 0.0;
  if (a >= 0) return b / m;                  // (-1, 1)
  return b >= 0 ? 2.0 - b / m : -2.0 - b / m; // [1, 2] and (-2, -1)
}

// The pencil angles of n image points q = (x[i], y[i], 1): angle[i] = pencil_angle(q . e1, q . e2),
// degenerate[i] = 1 where |q . e1| + |q . e2| <= 1e-12 (q on the pencil's axis: no angle). What
// the binning of a view's boundary end points needs, for every end point of every segment, per
// stack (engine/carve/view_contour.cpp): 18% of the contour carve's time as one point at a time
// (perf, BM_Carve/contour_reference_1thread). SIMD variants give exactly these values.
using PencilAngles = void (*)(const double e1[3], const double e2[3], const double* x, const double* y, int n,
                              double* angle, unsigned char* degenerate);
void pencil_angles_ref(const double e1[3], const double e2[3], const double* x, const double* y, int n, double* angle,
                       unsigned char* degenerate);

// Carves one beam against one view's boundary. in: n_in sorted disjoint intervals; out: up to
// max_out (the count in *n_out). A beam grazing a pixel staircase can be cut into more pieces than
// max_out: the narrowest gaps are then closed (material kept, as a hull must), so the answer always
// fits. Returns kCarveOk, or kCarveTooManyIntervals only past 1,024 crossings (out is then
// unspecified and the caller keeps the beam as it was).
int carve_beam_contour_ref(const ContourPencil& pencil, const BeamLine& beam, const double* in, int n_in,
                           int single_interval, double* out, int max_out, int* n_out);

// The crossing test of one beam against candidate segments cand[0 .. count): crosses[k] = 1 when
// segment cand[k] changes side of the beam's plane n (the half-open rule above), else 0.
// SIMD variants must give exactly these flags (same arithmetic, same order, no contraction).
using SegmentSideTest = void (*)(const ContourPencil& pencil, const double n[3], const int* cand, int count,
                                 unsigned char* crosses);
void segment_side_test_ref(const ContourPencil& pencil, const double n[3], const int* cand, int count,
                           unsigned char* crosses);

// carve_beam_contour_ref with the side test done by `test` (a SIMD variant); identical results.
int carve_beam_contour_with(SegmentSideTest test, const ContourPencil& pencil, const BeamLine& beam, const double* in,
                            int n_in, int single_interval, double* out, int max_out, int* n_out);

}  // namespace beamgrasp::kernels
