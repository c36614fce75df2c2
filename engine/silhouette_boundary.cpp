#include "engine/silhouette_boundary.hpp"

#include <algorithm>
#include <cstdint>

#include <opencv2/imgproc.hpp>

namespace beamgrasp {

BoundarySegments pixel_boundary(const cv::Mat& mask, OutsideImage outside, int max_run) {
  CV_Assert(mask.type() == CV_8UC1);
  const int w = mask.cols, h = mask.rows;
  const bool keep = outside == OutsideImage::Keep;
  BoundarySegments s;
  s.infinity_inside = keep;
  max_run = std::max(1, max_run);
  // Only the part of the image that can hold sides is scanned: with carve, the set pixels' bounding
  // box (the silhouette covers a fraction of the image); with keep, the whole image, whose border
  // meets the off-image region.
  cv::Rect box(0, 0, w, h);
  if (!keep) {
    box = cv::boundingRect(mask);
    if (box.area() == 0) return s;
  }
  // The region, 1 for inside, over the box padded by one pixel: off the image it is `keep`.
  const int pw = box.width + 2, ph = box.height + 2;
  std::vector<uint8_t> r(size_t(pw) * ph, keep ? 1 : 0);
  for (int y = -1; y <= box.height; ++y) {
    const int v = box.y + y;
    if (v < 0 || v >= h) continue;
    const uint8_t* row = mask.ptr<uint8_t>(v);
    uint8_t* out = &r[size_t(y + 1) * pw];
    for (int x = -1; x <= box.width; ++x) {
      const int u = box.x + x;
      if (u >= 0 && u < w) out[x + 1] = row[u] != 0;
    }
  }
  // at(x, y): the region at box-relative pixel (x, y), x, y in [-1, size].
  auto at = [&](int x, int y) { return r[size_t(y + 1) * pw + size_t(x + 1)]; };
  // Side between rows y - 1 and y at column x (horizontal), and between columns x - 1 and x at row y
  // (vertical), box-relative; x, y in [0, size].
  auto h_side = [&](int x, int y) { return at(x, y - 1) != at(x, y); };
  auto v_side = [&](int x, int y) { return at(x - 1, y) != at(x, y); };
  const double ox = box.x - 0.5, oy = box.y - 0.5;  // pixel coordinates of the box's corner (0, 0)
  // Horizontal runs. A run through a corner is broken there when a vertical side meets that corner
  // (a checkerboard corner: four sides meet).
  for (int y = 0; y <= box.height; ++y) {
    for (int x = 0; x < box.width;) {
      if (!h_side(x, y)) {
        ++x;
        continue;
      }
      int e = x + 1;
      while (e < box.width && e - x < max_run && h_side(e, y) && !v_side(e, y - 1) && !v_side(e, y)) ++e;
      s.add(ox + x, oy + y, ox + e, oy + y);
      x = e;
    }
  }
  for (int x = 0; x <= box.width; ++x) {
    for (int y = 0; y < box.height;) {
      if (!v_side(x, y)) {
        ++y;
        continue;
      }
      int e = y + 1;
      while (e < box.height && e - y < max_run && v_side(x, e) && !h_side(x - 1, e) && !h_side(x, e)) ++e;
      s.add(ox + x, oy + y, ox + x, oy + e);
      y = e;
    }
  }
  return s;
}

}  // namespace beamgrasp
