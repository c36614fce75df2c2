#include "engine/silhouette/silhouette_boundary.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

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

BoundarySegments subpixel_boundary(const cv::Mat& mask, const cv::Mat& coverage, OutsideImage outside, double outward_px) {
  CV_Assert(mask.type() == CV_8UC1);
  CV_Assert(coverage.empty() || (coverage.type() == CV_32FC1 && coverage.size() == mask.size()));
  const int w = mask.cols, h = mask.rows;
  const bool keep = outside == OutsideImage::Keep;
  BoundarySegments s;
  s.infinity_inside = keep;
  // The centres to trace over: with carve, the set pixels' bounding box and a ring of outside
  // round it; with keep, the whole image and a ring off it (inside).
  cv::Rect box(0, 0, w, h);
  if (!keep) {
    box = cv::boundingRect(mask);
    if (box.area() == 0) return s;
  }
  auto inside = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h) return keep;
    return mask.at<uint8_t>(y, x) != 0;
  };
  // The object's share of pixel (x, y), held to its side of one half; without an estimate, its side.
  auto share = [&](int x, int y, bool in) {
    const float a = (coverage.empty() || x < 0 || y < 0 || x >= w || y >= h) ? -1.0f : coverage.at<float>(y, x);
    return double(share_on_its_side(a, in));
  };
  // Where the boundary crosses from centre (x, y) to its neighbour (x + dx, y + dy), one of them
  // inside: computed from the pair alone, so both cells beside it get the same bits.
  auto crossing = [&](int x, int y, int dx, int dy, double& px, double& py) {
    int ax = x, ay = y, sx = dx, sy = dy;
    if (!inside(x, y)) ax = x + dx, ay = y + dy, sx = -dx, sy = -dy;  // A the inside one, stepping to B
    const int bx = ax + sx, by = ay + sy;
    const bool behind_in = inside(ax - sx, ay - sy), beyond_out = !inside(bx + sx, by + sy);
    const double t = (behind_in ? share(ax - sx, ay - sy, true) : 1.0) + share(ax, ay, true) + share(bx, by, false) +
                     (beyond_out ? share(bx + sx, by + sy, false) : 0.0) - 1.5;
    const double tc = std::clamp(t + outward_px, 0.01, 0.99);
    px = ax + tc * sx;
    py = ay + tc * sy;
  };
  // Cells with corners (x, y), (x + 1, y), (x + 1, y + 1), (x, y + 1); edges 0 top, 1 right,
  // 2 bottom, 3 left.
  auto edge_point = [&](int x, int y, int e, double& px, double& py) {
    switch (e) {
      case 0: crossing(x, y, 1, 0, px, py); break;
      case 1: crossing(x + 1, y, 0, 1, px, py); break;
      case 2: crossing(x, y + 1, 1, 0, px, py); break;
      default: crossing(x, y, 0, 1, px, py); break;
    }
  };
  auto join = [&](int x, int y, int e0, int e1) {
    double ax, ay, bx, by;
    edge_point(x, y, e0, ax, ay);
    edge_point(x, y, e1, bx, by);
    s.add(ax, ay, bx, by);
  };
  // Most cells lie wholly inside or outside. Eight of them at once are skipped where their nine
  // corner pixels on both rows hold one byte value (one 64-bit compare each way); the rest are
  // cased one by one.
  auto uniform_eight = [&](const uint8_t* a, const uint8_t* b, int x) {
    uint64_t a0, a1, b0, b1;
    std::memcpy(&a0, a + x, 8);
    std::memcpy(&a1, a + x + 1, 8);
    std::memcpy(&b0, b + x, 8);
    std::memcpy(&b1, b + x + 1, 8);
    return a0 == a1 && b0 == b1 && a0 == b0;
  };
  for (int y = box.y - 1; y < box.y + box.height; ++y) {
    const bool rows_in_image = y >= 0 && y + 1 < h;
    const uint8_t* row_a = rows_in_image ? mask.ptr<uint8_t>(y) : nullptr;
    const uint8_t* row_b = rows_in_image ? mask.ptr<uint8_t>(y + 1) : nullptr;
    for (int x = box.x - 1; x < box.x + box.width; ++x) {
      if (rows_in_image && x >= 0 && x + 9 <= w && uniform_eight(row_a, row_b, x)) {
        x += 7;  // cells x .. x + 7
        continue;
      }
      const int code = int(inside(x, y)) | int(inside(x + 1, y)) << 1 | int(inside(x + 1, y + 1)) << 2 |
                       int(inside(x, y + 1)) << 3;
      switch (code) {
        case 0: case 15: break;
        case 1: case 14: join(x, y, 3, 0); break;
        case 2: case 13: join(x, y, 0, 1); break;
        case 4: case 11: join(x, y, 1, 2); break;
        case 8: case 7: join(x, y, 2, 3); break;
        case 3: case 12: join(x, y, 3, 1); break;
        case 6: case 9: join(x, y, 0, 2); break;
        case 5: join(x, y, 3, 0), join(x, y, 1, 2); break;   // inside corners 0 and 2, cut apart
        default: join(x, y, 0, 1), join(x, y, 2, 3); break;  // 10: inside corners 1 and 3, cut apart
      }
    }
  }
  return s;
}

}  // namespace beamgrasp
