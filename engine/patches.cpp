#include "engine/patches.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "kernels/dispatch.hpp"
#include "kernels/facet_group.hpp"

namespace beamgrasp {

namespace {

// A graph as compressed rows: the neighbours of node i are nbr[first[i] .. first[i + 1]), ascending
// and without repeats.
struct Adjacency {
  std::vector<int> first, nbr;
  // From (node, neighbour) pairs, in any order: bucketed by node (counting sort), then each short
  // row sorted and its repeats dropped.
  Adjacency(size_t nodes, const std::vector<std::pair<int, int>>& links) : first(nodes + 1, 0) {
    std::vector<int> start(nodes + 1, 0);
    for (const auto& [a, b] : links) ++start[size_t(a) + 1];
    for (size_t i = 0; i < nodes; ++i) start[i + 1] += start[i];
    std::vector<int> bucket(links.size());
    {
      std::vector<int> fill(start.begin(), start.end() - 1);
      for (const auto& [a, b] : links) bucket[size_t(fill[size_t(a)]++)] = b;
    }
    nbr.reserve(links.size());
    for (size_t i = 0; i < nodes; ++i) {
      int* lo = bucket.data() + start[i];
      int* hi = bucket.data() + start[i + 1];
      std::sort(lo, hi);
      nbr.insert(nbr.end(), lo, std::unique(lo, hi));
      first[i + 1] = int(nbr.size());
    }
  }
  const int* begin(int i) const { return nbr.data() + first[size_t(i)]; }
  const int* end(int i) const { return nbr.data() + first[size_t(i) + 1]; }
  int size(int i) const { return first[size_t(i) + 1] - first[size_t(i)]; }
};

Adjacency vertex_neighbours(const TriangleMesh& mesh) {
  std::vector<std::pair<int, int>> links;
  links.reserve(6 * mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      links.emplace_back(t[k], t[(k + 1) % 3]);
      links.emplace_back(t[k], t[(k + 2) % 3]);
    }
  return Adjacency(mesh.vertices.size(), links);
}

// Facets sharing an edge are neighbours: through each vertex's facets (compressed rows by counting
// sort), the facets of both of an edge's vertices.
Adjacency facet_neighbours(const TriangleMesh& mesh) {
  const int n = int(mesh.triangles.size());
  const size_t nv = mesh.vertices.size();
  std::vector<int> first(nv + 1, 0);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++first[size_t(t[k]) + 1];
  for (size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
  std::vector<int> around(size_t(first.back()));
  {
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) around[size_t(fill[size_t(mesh.triangles[i][k])]++)] = i;
  }
  std::vector<std::pair<int, int>> links;
  links.reserve(3 * size_t(n));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[i][k], b = mesh.triangles[i][(k + 1) % 3];
      for (int x = first[size_t(a)]; x < first[size_t(a) + 1]; ++x) {
        const int g = around[size_t(x)];
        if (g == i) continue;
        for (int y = first[size_t(b)]; y < first[size_t(b) + 1]; ++y)
          if (around[size_t(y)] == g) {
            links.emplace_back(i, g);
            break;
          }
      }
    }
  return Adjacency(size_t(n), links);
}
}  // namespace

TriangleMesh smooth_surface(const TriangleMesh& mesh, int iterations) {
  TriangleMesh out = mesh;
  const Adjacency nb = vertex_neighbours(mesh);
  std::vector<Eigen::Vector3d> next(out.vertices.size());
  for (int it = 0; it < 2 * iterations; ++it) {
    const double w = it % 2 == 0 ? 0.5 : -0.53;  // Taubin's lambda, mu
    // Each vertex from the last pass alone: any core, the same sums in the same order.
    tbb::parallel_for(tbb::blocked_range<int>(0, int(out.vertices.size()), 1024), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i < r.end(); ++i) {
        if (nb.size(i) == 0) {
          next[size_t(i)] = out.vertices[size_t(i)];
          continue;
        }
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (const int* j = nb.begin(i); j != nb.end(i); ++j) mean += out.vertices[size_t(*j)];
        mean /= double(nb.size(i));
        next[size_t(i)] = out.vertices[size_t(i)] + w * (mean - out.vertices[size_t(i)]);
      }
    });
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
  const double cos_tol = std::cos(s.flatness_deg * std::numbers::pi / 180.0);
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
  // Neighbours in ascending facet order: the growth order, so the patches, depend on the mesh
  // alone (not on a hash table's layout).
  const Adjacency adj = facet_neighbours(mesh);
  // Grown breadth-first across neighbours only. Departures from the paper's seed test, for the
  // beam grid's surface whose small facets' normals scatter: seeds are taken largest facet first
  // (ties by index), and a facet is compared with the patch's running area-weighted plane (normal
  // and offset) rather than with the seed alone.
  std::vector<std::pair<double, int>> by_area(static_cast<size_t>(n));  // (-area, index): largest first, ties by index
  for (int i = 0; i < n; ++i) by_area[size_t(i)] = {-f.area[i], i};
  std::sort(by_area.begin(), by_area.end());
  std::vector<int> seeds(n);
  for (int i = 0; i < n; ++i) seeds[size_t(i)] = by_area[size_t(i)].second;
  int patches = 0;
  std::vector<int> queue;
  for (int seed : seeds) {
    if (labels[seed] >= 0) continue;
    labels[seed] = patches;
    queue.assign(1, seed);
    Eigen::Vector3d sum_n = f.area[seed] * f.normal[seed];
    double sum_d = f.area[seed] * f.offset[seed], sum_a = f.area[seed];
    // The running plane changes only when a facet joins: formed then, not per test (the same values).
    Eigen::Vector3d mean_n = sum_n.normalized();
    double mean_d = sum_d / sum_a;
    for (size_t q = 0; q < queue.size(); ++q)
      for (const int* it = adj.begin(queue[q]); it != adj.end(queue[q]); ++it) {
        const int g = *it;
        if (labels[g] >= 0) continue;
        const double plane_d = mean_n.dot(f.centroid[g]);
        if (mean_n.dot(f.normal[g]) >= cos_tol && std::abs(plane_d - mean_d) < s.distance_tol) {
          labels[g] = patches;
          queue.push_back(g);
          sum_n += f.area[g] * f.normal[g];
          sum_d += f.area[g] * f.offset[g];
          sum_a += f.area[g];
          mean_n = sum_n.normalized();
          mean_d = sum_d / sum_a;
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
