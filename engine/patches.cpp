#include "engine/patches.hpp"

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <unordered_map>

#include "kernels/dispatch.hpp"
#include "kernels/facet_group.hpp"

namespace beamgrasp {

namespace {
constexpr double kPi = 3.14159265358979323846;

std::vector<std::vector<int>> vertex_neighbours(const TriangleMesh& mesh) {
  std::vector<std::vector<int>> nb(mesh.vertices.size());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      nb[t[k]].push_back(t[(k + 1) % 3]);
      nb[t[k]].push_back(t[(k + 2) % 3]);
    }
  for (auto& v : nb) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  return nb;
}
}  // namespace

TriangleMesh smooth_surface(const TriangleMesh& mesh, int iterations) {
  TriangleMesh out = mesh;
  const auto nb = vertex_neighbours(mesh);
  std::vector<Eigen::Vector3d> next(out.vertices.size());
  for (int it = 0; it < 2 * iterations; ++it) {
    const double w = it % 2 == 0 ? 0.5 : -0.53;  // Taubin's lambda, mu
    for (size_t i = 0; i < out.vertices.size(); ++i) {
      if (nb[i].empty()) {
        next[i] = out.vertices[i];
        continue;
      }
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int j : nb[i]) mean += out.vertices[j];
      mean /= double(nb[i].size());
      next[i] = out.vertices[i] + w * (mean - out.vertices[i]);
    }
    out.vertices.swap(next);
  }
  return out;
}

Facets facet_geometry(const TriangleMesh& mesh) {
  Facets f;
  const size_t n = mesh.triangles.size();
  f.normal.resize(n);
  f.offset.resize(n);
  f.area.resize(n);
  f.centroid.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Eigen::Vector3d cr = (b - a).cross(c - a);
    const double len = cr.norm();
    f.area[i] = 0.5 * len;
    f.normal[i] = len > 0 ? Eigen::Vector3d(cr / len) : Eigen::Vector3d::UnitZ();
    f.centroid[i] = (a + b + c) / 3.0;
    f.offset[i] = f.normal[i].dot(f.centroid[i]);
  }
  return f;
}

int group_facets(const TriangleMesh& mesh, const Facets& f, const PatchSettings& s, std::vector<int>& labels) {
  const int n = int(mesh.triangles.size());
  labels.assign(n, -1);
  const double cos_tol = std::cos(s.flatness_deg * kPi / 180.0);
  if (!s.connected) {
    std::vector<double> nx(n), ny(n), nz(n);
    for (int i = 0; i < n; ++i) {
      nx[i] = f.normal[i].x();
      ny[i] = f.normal[i].y();
      nz[i] = f.normal[i].z();
    }
    return kernels::group_facets_with(kernels::active_kernels().facet_join, nx.data(), ny.data(), nz.data(),
                                      f.offset.data(), n, cos_tol, s.distance_tol, labels.data());
  }
  // Facets sharing an edge are neighbours.
  std::unordered_map<std::uint64_t, std::vector<int>> by_edge;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const auto [a, b] = std::minmax(mesh.triangles[i][k], mesh.triangles[i][(k + 1) % 3]);
      by_edge[(std::uint64_t(a) << 32) | std::uint64_t(b)].push_back(i);
    }
  std::vector<std::vector<int>> adj(n);
  for (const auto& [e, fs] : by_edge)
    for (int a : fs)
      for (int b : fs)
        if (a != b) adj[a].push_back(b);
  // Grown breadth-first across neighbours only. Departures from the paper's seed test, for the
  // beam grid's surface whose small facets' normals scatter: seeds are taken largest facet first
  // (ties by index), and a facet is compared with the patch's running area-weighted plane (normal
  // and offset) rather than with the seed alone.
  std::vector<int> seeds(n);
  for (int i = 0; i < n; ++i) seeds[i] = i;
  std::stable_sort(seeds.begin(), seeds.end(), [&](int a, int b) { return f.area[a] > f.area[b]; });
  int patches = 0;
  std::vector<int> queue;
  for (int seed : seeds) {
    if (labels[seed] >= 0) continue;
    labels[seed] = patches;
    queue.assign(1, seed);
    Eigen::Vector3d sum_n = f.area[seed] * f.normal[seed];
    double sum_d = f.area[seed] * f.offset[seed], sum_a = f.area[seed];
    for (size_t q = 0; q < queue.size(); ++q)
      for (int g : adj[queue[q]]) {
        if (labels[g] >= 0) continue;
        const Eigen::Vector3d mean_n = sum_n.normalized();
        const double plane_d = mean_n.dot(f.centroid[g]);
        if (mean_n.dot(f.normal[g]) >= cos_tol && std::abs(plane_d - sum_d / sum_a) < s.distance_tol) {
          labels[g] = patches;
          queue.push_back(g);
          sum_n += f.area[g] * f.normal[g];
          sum_d += f.area[g] * f.offset[g];
          sum_a += f.area[g];
        }
      }
    ++patches;
  }
  return patches;
}

std::vector<Patch> make_patches(const Facets& f, const std::vector<int>& labels, int count) {
  std::vector<Patch> p(count);
  for (size_t i = 0; i < labels.size(); ++i) {
    Patch& q = p[labels[i]];
    q.facets.push_back(int(i));
    q.area += f.area[i];
    q.normal += f.area[i] * f.normal[i];
    q.centroid += f.area[i] * f.centroid[i];
  }
  for (auto& q : p) {
    if (q.area > 0) q.centroid /= q.area;
    if (q.normal.norm() > 0) q.normal.normalize();
  }
  return p;
}

}  // namespace beamgrasp
