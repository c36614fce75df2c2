// Beam carving against one silhouette: the scalar reference (II.E), the specification the SIMD
// variants must match.
//
// Method. A beam is a line segment (its centre line) along one world axis, holding its occupied
// part as sorted, disjoint intervals [a, b] of the axis coordinate (mm). Carving it against a view:
//  1. The beam carries a lattice fixed by the beam alone: s_i = lattice_origin + i * lattice_step.
//     Only lattice points in or bracketing the current intervals are tested, so the view order,
//     streaming and threads cannot change which points are tested.
//  2. A point is inside the view when it lies more than min_depth (1 mm) in front of the camera
//     (camera coordinates formed as base + s * dir, BeamInCamera below)
//     and the mask is set at its nearest pixel (u, v rounded half away from zero), projected with
//     the view's distortion as cv::projectPoints does it. A point whose nearest pixel is off the
//     image is outside (outside_keep = 0: "carve") or inside (outside_keep = 1: "keep").
//  3. Each run of inside lattice points becomes an interval. Each end that has an outside lattice
//     neighbour is refined by bisection between the two until the bracket is at most refine_tol;
//     the end is put on the bracket's outside bound, so that the interval errs towards keeping
//     material (a hull must contain the object).
//  4. The view's intervals are intersected with the beam's current intervals (exact min / max),
//     which makes the result independent of view order. Intervals split where the view has gaps:
//     holes and concavities along a beam survive (full mode).
// Paper mode (single_interval = 1): the beam keeps one interval, shortened from both ends: from
// the first inside lattice point to the last one (refined as above), ignoring gaps between.
// Departure from the paper: the paper steps the endpoints inwards by a fixed increment; here the
// lattice plus bisection gives the endpoint to refine_tol at a cost of log2(step / tol) tests.
#pragma once

#include <cstdint>

#include "kernels/camera_project.hpp"

namespace beamgrasp::kernels {

struct SilhouetteView {
  ProjectionCamera camera;
  const std::uint8_t* mask;  // (height x stride) bytes, nonzero = object
  int stride;                // bytes per mask row
  int outside_keep;          // 1: a point off the image is not carved by this view
  double min_depth;          // mm, 1.0 in the spec
};

struct BeamLine {
  double origin[3];          // mm: the world point at axis coordinate 0... see axis
  int axis;                  // 0 = x, 1 = y, 2 = z: the beam runs along this world axis
  double lattice_origin;     // mm, axis coordinate of lattice point 0
  double lattice_step;       // mm, no coarser than the pixel footprint
};

// Status codes: kernels return them, never throw.
enum CarveStatus : int { kCarveOk = 0, kCarveTooManyIntervals = 1 };

// The beam's centre line in the view's camera frame, c(s) = base + s * dir: the point test forms
// every point's camera coordinates so (3 multiply-adds, not a rigid transform per point). base is
// the camera-frame image of the beam's point at axis coordinate 0, dir the rotation's column.
struct BeamInCamera {
  double base[3], dir[3];
};
// Out of line (carve_ref.cpp, baseline flags): the SIMD files call it, and an inline copy compiled
// with their ISA flags could be the one the linker keeps for baseline callers.
BeamInCamera beam_in_camera(const ProjectionCamera& cam, const BeamLine& beam);
inline void beam_point_in_camera(const BeamInCamera& b, double s, double c[3]) {
  c[0] = b.base[0] + s * b.dir[0];
  c[1] = b.base[1] + s * b.dir[1];
  c[2] = b.base[2] + s * b.dir[2];
}

// True when the point at axis coordinate s on the beam (its camera-frame line formed by
// beam_in_camera) is inside the view: the point test of step 2.
bool point_inside_view_at(const SilhouetteView& view, const BeamInCamera& line, double s);

// One beam's occupied part: `count` intervals (a0, b0, a1, b1, ...) of its axis coordinate, sorted
// and disjoint.
struct IntervalList {
  const double* ends = nullptr;
  int count = 0;
};
// Where a carve writes its intervals: room for `capacity`; `count` receives how many it wrote.
struct IntervalBuffer {
  double* ends = nullptr;
  int capacity = 0;
  int count = 0;
};
// How one view's runs become intervals (steps 3 and the paper mode above).
struct CarveRefine {
  double tol = 0.02;            // refine_tol: the bisection's final bracket, mm
  bool single_interval = false; // the paper's one interval per beam
};

// Carves one beam against one view.
// Inputs:  view    the silhouette and its camera
//          beam    the beam's line and lattice
//          in      its current intervals
//          refine  how runs become intervals
// Outputs: out     the carved intervals
// Returns kCarveOk, or kCarveTooManyIntervals (out then holds its first `capacity` intervals).
int carve_beam_ref(const SilhouetteView& view, const BeamLine& beam, IntervalList in, const CarveRefine& refine,
                   IntervalBuffer& out);

// Evaluates the point test of step 2 at lattice points first .. first + count - 1 of the beam:
// inside[k] = point_inside_view_at(view, beam_in_camera(view.camera, beam),
//                                  lattice_origin + (first + k) * lattice_step).
// SIMD variants must give exactly these flags (same arithmetic, same order, no contraction).
using LatticeTest = void (*)(const SilhouetteView& view, const BeamLine& beam, long first, int count,
                             unsigned char* inside);
void lattice_test_ref(const SilhouetteView& view, const BeamLine& beam, long first, int count, unsigned char* inside);

// carve_beam_ref with the lattice evaluated by `test` (a SIMD variant); identical results.
int carve_beam_with(LatticeTest test, const SilhouetteView& view, const BeamLine& beam, IntervalList in,
                    const CarveRefine& refine, IntervalBuffer& out);

// Intersects two sorted disjoint interval lists; returns the count written to out (at most max_out)
// or -1 when out would overflow.
int intersect_intervals(const double* a, int na, const double* b, int nb, double* out, int max_out);

}  // namespace beamgrasp::kernels
