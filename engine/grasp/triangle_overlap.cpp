#include "engine/grasp/triangle_overlap.hpp"

#include <utility>

namespace beamgrasp {

double signed_triangle_area(const Eigen::Vector2d t[3]) {
  return 0.5 * ((t[1].x() - t[0].x()) * (t[2].y() - t[0].y()) - (t[2].x() - t[0].x()) * (t[1].y() - t[0].y()));
}

double triangle_overlap_area(const Eigen::Vector2d a[3], const Eigen::Vector2d b[3]) {
  const double area_b = signed_triangle_area(b);
  if (area_b == 0.0 || signed_triangle_area(a) == 0.0) return 0.0;
  // A triangle clipped by three half-planes has at most 6 vertices; 9 leaves room for rounding.
  Eigen::Vector2d buf_a[9], buf_b[9];
  Eigen::Vector2d *poly = buf_a, *next = buf_b;
  int n = 3;
  for (int k = 0; k < 3; ++k) poly[k] = a[k];
  // b's vertices counter-clockwise, so "inside" is left of each edge.
  const Eigen::Vector2d bb[3] = {b[0], area_b > 0 ? b[1] : b[2], area_b > 0 ? b[2] : b[1]};
  for (int e = 0; e < 3 && n > 0; ++e) {
    const Eigen::Vector2d p = bb[e], d = bb[(e + 1) % 3] - p;
    auto side = [&](const Eigen::Vector2d& q) { return d.x() * (q.y() - p.y()) - d.y() * (q.x() - p.x()); };
    int m = 0;
    for (int i = 0; i < n && m < 9; ++i) {
      const Eigen::Vector2d& s = poly[i];
      const Eigen::Vector2d& t = poly[(i + 1) % n];
      const double ss = side(s), st = side(t);
      if (ss >= 0) next[m++] = s;
      if ((ss >= 0) != (st >= 0) && m < 9) next[m++] = s + (ss / (ss - st)) * (t - s);
    }
    n = m;
    std::swap(poly, next);
  }
  double twice = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& s = poly[i];
    const Eigen::Vector2d& t = poly[(i + 1) % n];
    twice += s.x() * t.y() - t.x() * s.y();
  }
  return 0.5 * (twice < 0 ? -twice : twice);
}

}  // namespace beamgrasp
