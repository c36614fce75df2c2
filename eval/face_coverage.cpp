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

// A true face's plane coordinates (u, w about its centroid) and its boundary there (the edges
// used once within the face).
struct FacePlane {
  Eigen::Vector3d u, w, centroid;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> boundary;
  Eigen::Vector2d flat(const Eigen::Vector3d& p) const { return Eigen::Vector2d(u.dot(p - centroid), w.dot(p - centroid)); }
};
FacePlane face_plane(const TriangleMesh& truth, const TrueFace& f) {
  FacePlane fp{f.normal.unitOrthogonal(), f.normal.cross(f.normal.unitOrthogonal()), f.centroid, {}};
  std::map<std::pair<Key, Key>, std::pair<int, std::pair<Eigen::Vector2d, Eigen::Vector2d>>> edge_use;
  for (int t : f.triangles)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d &p = truth.vertices[truth.triangles[size_t(t)][k]],
                            &q = truth.vertices[truth.triangles[size_t(t)][(k + 1) % 3]];
      Key a = key_of(p), b = key_of(q);
      if (b < a) std::swap(a, b);
      auto& e = edge_use[{a, b}];
      ++e.first;
      e.second = {fp.flat(p), fp.flat(q)};
    }
  for (const auto& [key, e] : edge_use)
    if (e.first == 1) fp.boundary.push_back(e.second);
  return fp;
}

// Whether a pad fits on the face: some sample lies pad_depth or more inside its boundary.
bool pad_fits(const FacePlane& fp, const std::vector<Sample>& samples, double pad_depth) {
  double deepest = 0;
  for (const Sample& sm : samples) {
    double d = 1e30;
    for (const auto& [a, b] : fp.boundary) d = std::min(d, segment_distance(fp.flat(sm.p), a, b));
    deepest = std::max(deepest, d);
  }
  return deepest >= pad_depth;
}

// The model's facets that could lie over the face (facing its way within the tilt, near its
// plane), bucketed by their footprint on the plane in 1 mm cells over the samples' box.
struct FacetBuckets {
  Eigen::Vector2d lo;
  int nx = 0, ny = 0;
  double cell = 1.0;
  std::vector<std::vector<int>> of;
  const std::vector<int>& at(const Eigen::Vector2d& q) const {
    const int x = std::clamp(int((q.x() - lo.x()) / cell), 0, nx - 1), y = std::clamp(int((q.y() - lo.y()) / cell), 0, ny - 1);
    return of[size_t(y) * size_t(nx) + size_t(x)];
  }
};
FacetBuckets facets_over(const TriangleMesh& surface, const Facets& model, const TrueFace& f, const FacePlane& fp,
                         const std::vector<Sample>& samples, double cos_tilt, const FaceCoverageSettings& s) {
  FacetBuckets b;
  Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
  for (const Sample& sm : samples) {
    lo = lo.cwiseMin(fp.flat(sm.p));
    hi = hi.cwiseMax(fp.flat(sm.p));
  }
  b.lo = lo;
  const double cell = b.cell;
  b.nx = int((hi.x() - lo.x()) / cell) + 1;
  b.ny = int((hi.y() - lo.y()) / cell) + 1;
  b.of.resize(size_t(b.nx) * size_t(b.ny));
  for (size_t t = 0; t < surface.triangles.size(); ++t) {
    const auto& tri = surface.triangles[t];
    const Eigen::Vector3d &pa3 = surface.vertices[tri[0]], &pb3 = surface.vertices[tri[1]], &pc3 = surface.vertices[tri[2]];
    if (model.area[t] == 0 || model.normal[t].dot(f.normal) < cos_tilt) continue;
    const double off = f.normal.dot(model.centroid[t] - f.centroid);
    if (std::abs(off) > s.max_offset + 2.0) continue;
    const Eigen::Vector2d pa = fp.flat(pa3), pb = fp.flat(pb3), pc = fp.flat(pc3);
    const Eigen::Vector2d tlo = pa.cwiseMin(pb).cwiseMin(pc), thi = pa.cwiseMax(pb).cwiseMax(pc);
    const int x0 = std::max(0, int(std::floor((tlo.x() - lo.x()) / cell))), x1 = std::min(b.nx - 1, int((thi.x() - lo.x()) / cell));
    const int y0 = std::max(0, int(std::floor((tlo.y() - lo.y()) / cell))), y1 = std::min(b.ny - 1, int((thi.y() - lo.y()) / cell));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) b.of[size_t(y) * size_t(b.nx) + size_t(x)].push_back(int(t));
  }
  return b;
}

// Whether some viewpoint sees the sample (in front of the face, the line to it clear of the truth).
bool seen_from_any(const RayScene& truth, const Sample& sm, const Eigen::Vector3d& normal,
                   const std::vector<Eigen::Vector3d>& viewpoints) {
  for (const Eigen::Vector3d& c : viewpoints) {
    const Eigen::Vector3d to = c - sm.p;
    if (to.dot(normal) <= 0) continue;
    if (!truth.occluded(sm.p + 1e-3 * normal, to.normalized(), 0.0, to.norm())) return true;
  }
  return false;
}

// The model facet over the sample, within max_offset along the face's normal (the nearest), or -1.
int facet_over(const TriangleMesh& surface, const Facets& model, const FacetBuckets& buckets, const FacePlane& fp,
               const Sample& sm, const Eigen::Vector3d& normal, double max_offset) {
  const Eigen::Vector2d q = fp.flat(sm.p);
  int best = -1;
  double best_t = max_offset;
  for (int t : buckets.at(q)) {
    const auto& tri = surface.triangles[size_t(t)];
    const Eigen::Vector3d &a = surface.vertices[tri[0]], &b = surface.vertices[tri[1]], &c = surface.vertices[tri[2]];
    if (!inside_triangle(q, fp.flat(a), fp.flat(b), fp.flat(c))) continue;
    const Eigen::Vector3d& nf = model.normal[size_t(t)];
    const double along = nf.dot(a - sm.p) / nf.dot(normal);  // sm.p + along * normal lies on the facet
    if (std::abs(along) <= best_t) {
      best_t = std::abs(along);
      best = t;
    }
  }
  return best;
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
    const FacePlane fp = face_plane(truth, f);
    const std::vector<Sample> samples = samples_on(truth, f, s.sample_step);
    if (!pad_fits(fp, samples, s.pad_depth)) continue;
    const FacetBuckets buckets = facets_over(surface, model, f, fp, samples, cos_tilt, s);
    FaceCoverage fc;
    fc.normal = f.normal;
    fc.centroid = f.centroid;
    fc.area = f.area;
    std::map<int, double> by_patch;
    for (const Sample& sm : samples) {
      if (sm.p.z() < s.table_clearance || !seen_from_any(scene, sm, f.normal, viewpoints)) continue;
      fc.seen_area += sm.weight;
      const int best = facet_over(surface, model, buckets, fp, sm, f.normal, s.max_offset);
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
