#include "eval/face_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <tuple>
#include <unordered_map>

#include "engine/grasp/patches.hpp"
#include "engine/core/raycast.hpp"
#include "engine/core/union_find.hpp"

namespace beamgrasp {

namespace {

using Key = std::tuple<std::int64_t, std::int64_t, std::int64_t>;

// Vertices of separately built parts meet at equal coordinates, not equal indices: edges are keyed
// by position (to a micrometre).
Key key_of(const Eigen::Vector3d& p) {
  return {std::llround(p.x() * 1e3), std::llround(p.y() * 1e3), std::llround(p.z() * 1e3)};
}

struct TrueFace {
  std::vector<int> triangles;
  Eigen::Vector3d normal{0, 0, 0}, centroid{0, 0, 0};
  double area = 0;
};

// Edge-connected, coplanar triangles of the true mesh.
std::vector<TrueFace> true_faces(const TriangleMesh& m, const FaceCoverageSettings& s) {
  const int n = int(m.triangles.size());
  const Facets g = facet_geometry(m);
  const std::vector<Eigen::Vector3d>& normal = g.normal;
  const std::vector<double>& area = g.area;
  const std::vector<double>& offset = g.offset;
  std::map<std::pair<Key, Key>, std::vector<int>> edges;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      Key a = key_of(m.vertices[m.triangles[size_t(i)][k]]), b = key_of(m.vertices[m.triangles[size_t(i)][(k + 1) % 3]]);
      if (b < a) std::swap(a, b);
      edges[{a, b}].push_back(i);
    }
  const double cos_tol = std::cos(s.coplanar_deg * std::numbers::pi / 180.0);
  UnionFind uf(n);
  for (const auto& [e, tris] : edges)
    for (size_t x = 0; x < tris.size(); ++x)
      for (size_t y = x + 1; y < tris.size(); ++y) {
        const int a = tris[x], b = tris[y];
        if (area[size_t(a)] == 0 || area[size_t(b)] == 0) continue;
        if (normal[size_t(a)].dot(normal[size_t(b)]) >= cos_tol &&
            std::abs(offset[size_t(a)] - offset[size_t(b)]) <= s.coplanar_mm)
          uf.join(a, b);
      }
  std::unordered_map<int, size_t> index;
  std::vector<TrueFace> faces;
  for (int i = 0; i < n; ++i) {
    if (area[size_t(i)] == 0) continue;
    const int r = uf.find(i);
    auto [it, fresh] = index.try_emplace(r, faces.size());
    if (fresh) faces.emplace_back();
    TrueFace& f = faces[it->second];
    f.triangles.push_back(i);
    f.area += area[size_t(i)];
    f.normal += area[size_t(i)] * normal[size_t(i)];
    f.centroid += area[size_t(i)] * g.centroid[size_t(i)];
  }
  for (auto& f : faces) {
    f.normal.normalize();
    f.centroid /= f.area;
  }
  return faces;
}

double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

bool inside_triangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const Eigen::Vector2d& c) {
  const double d0 = cross2(b - a, p - a), d1 = cross2(c - b, p - b), d2 = cross2(a - c, p - c);
  return (d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0);
}

struct Sample {
  Eigen::Vector3d p;
  double weight;
};

// Centroids of a k x k subdivision of each triangle, each weighing its share of the area.
std::vector<Sample> samples_on(const TriangleMesh& m, const TrueFace& f, double step) {
  std::vector<Sample> out;
  for (int t : f.triangles) {
    const auto& tri = m.triangles[size_t(t)];
    const Eigen::Vector3d &a = m.vertices[tri[0]], &b = m.vertices[tri[1]], &c = m.vertices[tri[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int k = std::max(1, int(std::ceil(longest / step)));
    const double w = 0.5 * (b - a).cross(c - a).norm() / double(k * k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        out.push_back({a + ((i + 1.0 / 3) / k) * (b - a) + ((j + 1.0 / 3) / k) * (c - a), w});
        if (i + j < k - 1) out.push_back({a + ((i + 2.0 / 3) / k) * (b - a) + ((j + 2.0 / 3) / k) * (c - a), w});
      }
  }
  return out;
}

}  // namespace

std::vector<FaceCoverage> face_coverage(const TriangleMesh& truth, const TriangleMesh& surface,
                                        const std::vector<int>& labels,
                                        const std::vector<Eigen::Vector3d>& viewpoints,
                                        const FaceCoverageSettings& s) {
  RayScene scene;
  scene.add_mesh(truth, 0);
  scene.commit();
  const double cos_tilt = std::cos(s.max_tilt_deg * std::numbers::pi / 180.0);
  const Facets model = facet_geometry(surface);  // once, for every face
  std::vector<FaceCoverage> out;
  for (const TrueFace& f : true_faces(truth, s)) {
    // The face's plane coordinates and its boundary (edges used once within the face).
    const Eigen::Vector3d u = f.normal.unitOrthogonal(), w = f.normal.cross(u);
    auto flat = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d(u.dot(p - f.centroid), w.dot(p - f.centroid)); };
    std::map<std::pair<Key, Key>, std::pair<int, std::pair<Eigen::Vector2d, Eigen::Vector2d>>> edge_use;
    for (int t : f.triangles)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d &p = truth.vertices[truth.triangles[size_t(t)][k]],
                              &q = truth.vertices[truth.triangles[size_t(t)][(k + 1) % 3]];
        Key a = key_of(p), b = key_of(q);
        if (b < a) std::swap(a, b);
        auto& e = edge_use[{a, b}];
        ++e.first;
        e.second = {flat(p), flat(q)};
      }
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> boundary;
    for (const auto& [key, e] : edge_use)
      if (e.first == 1) boundary.push_back(e.second);
    const std::vector<Sample> samples = samples_on(truth, f, s.sample_step);
    double deepest = 0;
    for (const Sample& sm : samples) {
      double d = 1e30;
      for (const auto& [a, b] : boundary) d = std::min(d, segment_distance(flat(sm.p), a, b));
      deepest = std::max(deepest, d);
    }
    if (deepest < s.pad_depth) continue;

    // The model's facets that could lie over the face, bucketed by their footprint on its plane.
    Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
    for (const Sample& sm : samples) {
      lo = lo.cwiseMin(flat(sm.p));
      hi = hi.cwiseMax(flat(sm.p));
    }
    const double cell = 1.0;
    const int nx = int((hi.x() - lo.x()) / cell) + 1, ny = int((hi.y() - lo.y()) / cell) + 1;
    std::vector<std::vector<int>> bucket(size_t(nx) * size_t(ny));
    for (size_t t = 0; t < surface.triangles.size(); ++t) {
      const auto& tri = surface.triangles[t];
      const Eigen::Vector3d &a = surface.vertices[tri[0]], &b = surface.vertices[tri[1]], &c = surface.vertices[tri[2]];
      if (model.area[t] == 0 || model.normal[t].dot(f.normal) < cos_tilt) continue;
      const double off = f.normal.dot(model.centroid[t] - f.centroid);
      if (std::abs(off) > s.max_offset + 2.0) continue;
      const Eigen::Vector2d pa = flat(a), pb = flat(b), pc = flat(c);
      const Eigen::Vector2d tlo = pa.cwiseMin(pb).cwiseMin(pc), thi = pa.cwiseMax(pb).cwiseMax(pc);
      const int x0 = std::max(0, int(std::floor((tlo.x() - lo.x()) / cell))), x1 = std::min(nx - 1, int((thi.x() - lo.x()) / cell));
      const int y0 = std::max(0, int(std::floor((tlo.y() - lo.y()) / cell))), y1 = std::min(ny - 1, int((thi.y() - lo.y()) / cell));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) bucket[size_t(y) * size_t(nx) + size_t(x)].push_back(int(t));
    }

    FaceCoverage fc;
    fc.normal = f.normal;
    fc.centroid = f.centroid;
    fc.area = f.area;
    std::map<int, double> by_patch;
    for (const Sample& sm : samples) {
      if (sm.p.z() < s.table_clearance) continue;
      bool seen = false;
      for (const Eigen::Vector3d& c : viewpoints) {
        const Eigen::Vector3d to = c - sm.p;
        if (to.dot(f.normal) <= 0) continue;
        if (!scene.occluded(sm.p + 1e-3 * f.normal, to.normalized(), 0.0, to.norm())) {
          seen = true;
          break;
        }
      }
      if (!seen) continue;
      fc.seen_area += sm.weight;
      const Eigen::Vector2d q = flat(sm.p);
      const int x = std::clamp(int((q.x() - lo.x()) / cell), 0, nx - 1), y = std::clamp(int((q.y() - lo.y()) / cell), 0, ny - 1);
      int best = -1;
      double best_t = s.max_offset;
      for (int t : bucket[size_t(y) * size_t(nx) + size_t(x)]) {
        const auto& tri = surface.triangles[size_t(t)];
        const Eigen::Vector3d &a = surface.vertices[tri[0]], &b = surface.vertices[tri[1]], &c = surface.vertices[tri[2]];
        if (!inside_triangle(q, flat(a), flat(b), flat(c))) continue;
        const Eigen::Vector3d& nf = model.normal[size_t(t)];
        const double along = nf.dot(a - sm.p) / nf.dot(f.normal);  // sm.p + along * normal lies on the facet
        if (std::abs(along) <= best_t) {
          best_t = std::abs(along);
          best = t;
        }
      }
      if (best >= 0) by_patch[labels[size_t(best)]] += sm.weight;
    }
    if (fc.seen_area == 0) continue;
    fc.patches = int(by_patch.size());
    for (const auto& [patch, weight] : by_patch)
      if (weight / fc.seen_area > fc.covered) {
        fc.covered = weight / fc.seen_area;
        fc.best_patch = patch;
      }
    out.push_back(fc);
  }
  return out;
}

}  // namespace beamgrasp
