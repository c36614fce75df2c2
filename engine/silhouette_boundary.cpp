#include "engine/silhouette_boundary.hpp"

#include <algorithm>

namespace beamgrasp {

BoundarySegments pixel_boundary(const cv::Mat& mask, OutsideImage outside, int max_run) {
  CV_Assert(mask.type() == CV_8UC1);
  const int w = mask.cols, h = mask.rows;
  const bool keep = outside == OutsideImage::Keep;
  // region(u, v) on the padded grid: off the image it is `keep`.
  auto region = [&](int u, int v) {
    if (u < 0 || v < 0 || u >= w || v >= h) return keep;
    return mask.ptr<uint8_t>(v)[u] != 0;
  };
  // Side between rows v - 1 and v at column u (horizontal, y = v - 0.5), and between columns u - 1
  // and u at row v (vertical, x = u - 0.5).
  auto h_side = [&](int u, int v) { return region(u, v - 1) != region(u, v); };
  auto v_side = [&](int u, int v) { return region(u - 1, v) != region(u, v); };
  BoundarySegments s;
  s.infinity_inside = keep;
  max_run = std::max(1, max_run);
  // Horizontal runs. A run through the corner (u - 0.5, v - 0.5) is broken there when a vertical side
  // meets that corner (a checkerboard corner: four sides meet).
  for (int v = 0; v <= h; ++v) {
    for (int u = 0; u < w;) {
      if (!h_side(u, v)) {
        ++u;
        continue;
      }
      int e = u + 1;
      while (e < w && e - u < max_run && h_side(e, v) && !v_side(e, v - 1) && !v_side(e, v)) ++e;
      s.add(u - 0.5, v - 0.5, e - 0.5, v - 0.5);
      u = e;
    }
  }
  for (int u = 0; u <= w; ++u) {
    for (int v = 0; v < h;) {
      if (!v_side(u, v)) {
        ++v;
        continue;
      }
      int e = v + 1;
      while (e < h && e - v < max_run && v_side(u, e) && !h_side(u - 1, e) && !h_side(u, e)) ++e;
      s.add(u - 0.5, v - 0.5, u - 0.5, e - 0.5);
      v = e;
    }
  }
  return s;
}

}  // namespace beamgrasp
