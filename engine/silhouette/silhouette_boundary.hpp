// A silhouette's boundary as straight segments in pixel coordinates: what the contour carve
// (kernels/contour_carve.hpp) crosses beams with.
//
// This is the interface between segmentation and carving, and there are two producers:
// - pixel_boundary: the sides of the mask's pixel squares, so the carve sees exactly the region the
//   lattice kernel samples (a point is inside when its nearest pixel is set), without the lattice.
// - subpixel_boundary: the boundary between pixel centres, where the grey levels put it
//   (Silhouette::coverage). The mask's pixel squares put every boundary point up to half a pixel
//   off, and the carve copies that error onto every beam end; the grey levels know better.
// Both keep the contract below, which is all the carve relies on.
#pragma once

#include <algorithm>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/capture.hpp"

namespace beamgrasp {

// Segment k runs from (x0[k], y0[k]) to (x1[k], y1[k]), pixel coordinates (pixel centres at integers).
// Contract: every end point is shared, with bit-identical coordinates, by an even number of segments
// (the segments close into curves); infinity_inside says what lies beyond them all.
struct BoundarySegments {
  std::vector<double> x0, y0, x1, y1;
  bool infinity_inside = false;  // true: off the image counts as inside (outside_image = keep)
  size_t size() const { return x0.size(); }
  void add(double ax, double ay, double bx, double by) {
    x0.push_back(ax);
    y0.push_back(ay);
    x1.push_back(bx);
    y1.push_back(by);
  }
};

// The boundary of the region "mask set" (with outside = Keep: "mask set, or off the image"): the
// sides of pixel squares [u - 0.5, u + 0.5) x [v - 0.5, v + 0.5) with the region on one side only.
// Collinear sides are joined into runs of at most max_run px, broken where a run meets another
// boundary side (so that segments meet only at their ends).
BoundarySegments pixel_boundary(const cv::Mat& mask, OutsideImage outside, int max_run = 1 << 30);

// The boundary of the same region traced between pixel centres (marching squares: a centre is
// inside when its mask pixel is set, off the image when outside = Keep), each crossing of two
// neighbouring centres, A inside and B outside, placed at t from A towards B with
//   t = a[-1] + a[A] + a[B] + a[2] - 3/2,
// the object's share summed over the line of four pixels A - 1, A, B, B + 1 (`coverage`, taken as
// 1 inside and 0 outside where it has no estimate, and held to the mask's side of one half). Along
// a row of pixels, the summed share of a straight edge is its exact position on the row's centre
// line, whatever the blur, as long as its mixed pixels lie within the four: edges steeper than
// 1 in 2 on rows, and by symmetry on columns. t is kept within [0.01, 0.99] of the way, so the
// centres keep their sides. Where a cell has its inside corners on one diagonal, they are cut off
// from each other. `coverage` empty: every crossing half way (the mask alone). Segments are at
// most a pixel and a half long: straight enough under any lens the rig has. `outward_px` moves every
// crossing that much further from A towards B (within the same [0.01, 0.99]): the tolerance a set of
// views calibrated to a fraction of a pixel needs (ModelSettings::rim_tolerance_px).
BoundarySegments subpixel_boundary(const cv::Mat& mask, const cv::Mat& coverage, OutsideImage outside,
                                   double outward_px = 0.0);

// The object's share a of one pixel (Silhouette::coverage), held to the pixel's own side of one
// half so that the shares never contradict the mask: at least 1/2 inside, at most `outside_cap`
// outside; without an estimate (a < 0), its side: 1 inside, 0 outside. subpixel_boundary and the
// silhouette's margin both judge shares by it.
inline float share_on_its_side(float a, bool inside, float outside_cap = 0.5f) {
  if (a < 0) return inside ? 1.0f : 0.0f;
  return inside ? std::clamp(a, 0.5f, 1.0f) : std::clamp(a, 0.0f, outside_cap);
}

}  // namespace beamgrasp
