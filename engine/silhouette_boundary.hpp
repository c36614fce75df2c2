// A silhouette's boundary as straight segments in pixel coordinates: what the contour carve
// (kernels/contour_carve.hpp) crosses beams with.
//
// This is the interface between segmentation and carving. Today the segments come from the mask
// (pixel_boundary): the edges of its pixel squares, so the carve sees exactly the region the lattice
// kernel samples (a point is inside when its nearest pixel is set), without the lattice. A sub-pixel
// boundary (a contour traced on the grey levels) can replace it without any change to the carve,
// provided it keeps the contract below.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "engine/capture.hpp"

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

}  // namespace beamgrasp
