#include "robot/sim/solids.hpp"

#include <cmath>
#include <numbers>

namespace beamgrasp::sim {

using std::numbers::pi;

TriangleMesh prism(const Polygon& poly, double z0, double z1, const Pose& where) {
  TriangleMesh m;
  const int n = int(poly.size());
  for (const auto& p : poly) m.vertices.emplace_back(p.x(), p.y(), z0);
  for (const auto& p : poly) m.vertices.emplace_back(p.x(), p.y(), z1);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.emplace_back(i, j, n + j);
    m.triangles.emplace_back(i, n + j, n + i);
  }
  for (int i = 1; i + 1 < n; ++i) {
    m.triangles.emplace_back(0, i + 1, i);          // bottom, -z
    m.triangles.emplace_back(n, n + i, n + i + 1);  // top, +z
  }
  return transformed(m, where);
}

Polygon rectangle(double sx, double sy, double cx, double cy) {
  return {{cx - sx / 2, cy - sy / 2}, {cx + sx / 2, cy - sy / 2}, {cx + sx / 2, cy + sy / 2}, {cx - sx / 2, cy + sy / 2}};
}

Polygon regular(int n, double r, double phase) {
  Polygon p;
  for (int i = 0; i < n; ++i) p.emplace_back(r * std::cos(phase + 2 * pi * i / n), r * std::sin(phase + 2 * pi * i / n));
  return p;
}

Polygon rounded_rectangle(double sx, double sy, double r, int n) {
  Polygon p;
  const double hx = sx / 2 - r, hy = sy / 2 - r;
  const Eigen::Vector2d centres[4] = {{hx, -hy}, {hx, hy}, {-hx, hy}, {-hx, -hy}};
  for (int c = 0; c < 4; ++c)
    for (int i = 0; i <= n; ++i) {
      const double a = -pi / 2 + c * pi / 2 + (pi / 2) * i / n;
      p.push_back(centres[c] + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  return p;
}

Loft loft(const std::vector<std::vector<Eigen::Vector3d>>& rings) {
  Loft l;
  const int n = int(rings.front().size()), k = int(rings.size());
  for (const auto& r : rings) l.mesh.vertices.insert(l.mesh.vertices.end(), r.begin(), r.end());
  for (int s = 0; s + 1 < k; ++s)
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n, a = s * n, b = (s + 1) * n;
      l.mesh.triangles.emplace_back(a + i, a + j, b + j);
      l.mesh.triangles.emplace_back(a + i, b + j, b + i);
    }
  const int last = (k - 1) * n;
  for (int i = 1; i + 1 < n; ++i) {
    l.mesh.triangles.emplace_back(0, i + 1, i);
    l.mesh.triangles.emplace_back(last, last + i, last + i + 1);
  }
  for (int s = 0; s + 1 < k; ++s) {
    ConvexPart p = rings[size_t(s)];
    p.insert(p.end(), rings[size_t(s + 1)].begin(), rings[size_t(s + 1)].end());
    l.parts.push_back(std::move(p));
  }
  return l;
}

Loft revolve(const std::vector<Eigen::Vector2d>& radius_z, int n) {
  std::vector<std::vector<Eigen::Vector3d>> rings;
  // A radius of 0 is a ring shrunk to (nearly) a point: the fans and the hulls stay valid.
  for (const auto& rz : radius_z) {
    std::vector<Eigen::Vector3d> ring;
    const double r = std::max(rz.x(), 1e-3);
    for (int i = 0; i < n; ++i)
      ring.emplace_back(r * std::cos(2 * pi * i / n), r * std::sin(2 * pi * i / n), rz.y());
    rings.push_back(std::move(ring));
  }
  return loft(rings);
}

}  // namespace beamgrasp::sim
