#include "engine/grasp/patches.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/core/union_find.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/facet_group.hpp"

namespace beamgrasp {

namespace {

// A graph as compressed rows: the neighbours of node i are nbr[first[i] .. first[i + 1]), ascending
// and without repeats.
struct Adjacency {
  std::vector<int> first, nbr;
  Adjacency() = default;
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
  // Each vertex's facets were filled in facet order, so they are ascending: an edge's facets are
  // the merge of its two vertices' lists. Facet i's row is complete once its three edges are
  // merged, and rows come in facet order, so the compressed rows are written as they come.
  Adjacency adj;
  adj.first.assign(size_t(n) + 1, 0);
  adj.nbr.reserve(3 * size_t(n));
  for (int i = 0; i < n; ++i) {
    const size_t row = adj.nbr.size();
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[i][k], b = mesh.triangles[i][(k + 1) % 3];
      int x = first[size_t(a)], y = first[size_t(b)];
      const int x_end = first[size_t(a) + 1], y_end = first[size_t(b) + 1];
      while (x < x_end && y < y_end) {
        const int g = around[size_t(x)], h = around[size_t(y)];
        if (g < h) {
          ++x;
        } else if (h < g) {
          ++y;
        } else {
          if (g != i) adj.nbr.push_back(g);
          ++x;
          ++y;
        }
      }
    }
    std::sort(adj.nbr.begin() + long(row), adj.nbr.end());
    adj.nbr.erase(std::unique(adj.nbr.begin() + long(row), adj.nbr.end()), adj.nbr.end());
    adj.first[size_t(i) + 1] = int(adj.nbr.size());
  }
  return adj;
}

// Bilateral filtering of the facet normals (Zheng, Fu, Au and Tai, "Bilateral Normal Filtering for
// Mesh Denoising", 2011), the similarity term only: each normal becomes the mean of its own and its
// edge neighbours' normals, weighted by area and by exp(-|n_i - n_j|^2 / 2 sigma^2). The beam
// grid's staircase tilts neighbouring facets by 20-45 degrees either way and averages out; across
// a real edge the normals stay apart, so the grouping below still stops there. Each pass reads
// only the last one: any core, the same sums in the same order. The similarity is symmetric
// (|n_i - n_j|^2 and |n_j - n_i|^2 are the same sum of the same squares), so each pass takes it once
// per edge, half the exponentials, and each facet then reads its neighbours' in its own order.
std::vector<Eigen::Vector3d> filtered_normals(const Facets& f, const Adjacency& adj, int iterations,
                                              double sigma_deg) {
  std::vector<Eigen::Vector3d> cur = f.normal, next(cur.size());
  const double chord = 2.0 * std::sin(sigma_deg * std::numbers::pi / 360.0);  // |n_i - n_j| at sigma
  const double inv_two_sigma2 = 1.0 / (2.0 * chord * chord);
  // Each neighbour slot of the adjacency names its edge; an edge's two facets, lower first.
  const int n = int(cur.size());
  std::vector<int> edge_of(adj.nbr.size(), -1);
  std::vector<std::pair<int, int>> edges;
  edges.reserve(adj.nbr.size() / 2);
  for (int i = 0; i < n; ++i)
    for (int k = adj.first[size_t(i)]; k < adj.first[size_t(i) + 1]; ++k)
      if (adj.nbr[size_t(k)] > i) {
        edge_of[size_t(k)] = int(edges.size());
        edges.emplace_back(i, adj.nbr[size_t(k)]);
      }
  for (int i = 0; i < n; ++i)  // the higher facet's slot: found in the lower one's sorted row
    for (int k = adj.first[size_t(i)]; k < adj.first[size_t(i) + 1]; ++k) {
      const int j = adj.nbr[size_t(k)];
      if (j >= i) continue;
      const int* at = std::lower_bound(adj.begin(j), adj.end(j), i);
      edge_of[size_t(k)] = edge_of[size_t(at - adj.nbr.data())];
    }
  std::vector<double> similarity(edges.size());
  for (int it = 0; it < iterations; ++it) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, edges.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t e = r.begin(); e < r.end(); ++e)
        similarity[e] = std::exp(-(cur[size_t(edges[e].first)] - cur[size_t(edges[e].second)]).squaredNorm() * inv_two_sigma2);
    });
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 2048), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i < r.end(); ++i) {
        Eigen::Vector3d sum = f.area[size_t(i)] * cur[size_t(i)];
        for (int k = adj.first[size_t(i)]; k < adj.first[size_t(i) + 1]; ++k) {
          const int j = adj.nbr[size_t(k)];
          sum += f.area[size_t(j)] * similarity[size_t(edge_of[size_t(k)])] * cur[size_t(j)];
        }
        const double len = sum.norm();
        next[size_t(i)] = len > 0 ? Eigen::Vector3d(sum / len) : cur[size_t(i)];
      }
    });
    cur.swap(next);
  }
  return cur;
}

}  // namespace

// A stable radix sort on the areas' bits (the bit patterns of non-negative doubles order as their
// values do), a byte at a time, skipping the bytes all keys share: for 12,000 facets about a
// third of std::sort's time (perf of BM_Plan/bracket_tilted/200: 4.3% of the samples -> 1.2%).
std::vector<int> largest_first(const std::vector<double>& area) {
  const size_t n = area.size();
  std::vector<std::uint64_t> key(n);
  for (size_t i = 0; i < n; ++i) key[i] = ~std::bit_cast<std::uint64_t>(area[i]);  // ascending key: largest area first
  std::vector<int> order(n), next(n);
  for (size_t i = 0; i < n; ++i) order[i] = int(i);
  for (int shift = 0; shift < 64; shift += 8) {
    size_t count[257] = {};
    for (size_t i = 0; i < n; ++i) ++count[((key[i] >> shift) & 0xFF) + 1];
    if (std::any_of(count + 1, count + 257, [&](size_t c) { return c == n; })) continue;  // one digit for all
    for (int d = 0; d < 256; ++d) count[d + 1] += count[d];
    for (int i : order) next[count[(key[size_t(i)] >> shift) & 0xFF]++] = i;
    order.swap(next);
  }
  return order;
}

namespace {

// A patch's plane as running sums: area, area-weighted normal and centroid.
struct PlaneSums {
  double area = 0;
  Eigen::Vector3d normal_sum{0, 0, 0}, centroid_sum{0, 0, 0};
  void add(double a, const Eigen::Vector3d& n, const Eigen::Vector3d& c) {
    area += a;
    normal_sum += a * n;
    centroid_sum += a * c;
  }
  void add(const PlaneSums& o) {
    area += o.area;
    normal_sum += o.normal_sum;
    centroid_sum += o.centroid_sum;
  }
  Eigen::Vector3d normal() const { return normal_sum.normalized(); }
  Eigen::Vector3d centroid() const { return centroid_sum / area; }
};

// Grown breadth-first across neighbours only, from each seed in turn. Departures from the paper's
// seed test, for the beam grid's surface whose small facets' normals scatter: a facet's filtered
// normal is compared with the patch's running mean, and its centroid with the plane through the
// patch's running centroid (rather than with the seed alone). Returns the number of patches.
int grow_patches(const Facets& f, const std::vector<Eigen::Vector3d>& normal, const Adjacency& adj,
                 const std::vector<int>& seeds, double cos_tol, double distance_tol, std::vector<int>& labels) {
  int patches = 0;
  std::vector<int> queue;
  for (int seed : seeds) {
    if (labels[size_t(seed)] >= 0) continue;
    labels[size_t(seed)] = patches;
    queue.assign(1, seed);
    PlaneSums plane;
    plane.add(f.area[size_t(seed)], normal[size_t(seed)], f.centroid[size_t(seed)]);
    // The running plane changes only when a facet joins: formed then, not per test.
    Eigen::Vector3d mean_n = normal[size_t(seed)], mean_c = f.centroid[size_t(seed)];
    for (size_t q = 0; q < queue.size(); ++q)
      for (const int* it = adj.begin(queue[q]); it != adj.end(queue[q]); ++it) {
        const int g = *it;
        if (labels[size_t(g)] >= 0) continue;
        if (mean_n.dot(normal[size_t(g)]) >= cos_tol && std::abs(mean_n.dot(f.centroid[size_t(g)] - mean_c)) < distance_tol) {
          labels[size_t(g)] = patches;
          queue.push_back(g);
          plane.add(f.area[size_t(g)], normal[size_t(g)], f.centroid[size_t(g)]);
          mean_n = plane.normal();
          mean_c = plane.centroid();
        }
      }
    ++patches;
  }
  return patches;
}

// Per patch (after the unions so far): its plane sums, and its neighbouring patches as sorted
// (patch, patch) pairs.
void patch_planes(const Facets& f, const std::vector<Eigen::Vector3d>& normal, const Adjacency& adj,
                  const std::vector<int>& grown, UnionFind& joined, std::vector<PlaneSums>& planes,
                  std::vector<std::pair<int, int>>& touching) {
  planes.assign(joined.parent.size(), PlaneSums{});
  touching.clear();
  for (size_t i = 0; i < grown.size(); ++i) {
    const int a = joined.find(grown[i]);
    planes[size_t(a)].add(f.area[i], normal[i], f.centroid[i]);
    for (const int* j = adj.begin(int(i)); j != adj.end(int(i)); ++j) {
      const int b = joined.find(grown[size_t(*j)]);
      if (a < b) touching.emplace_back(a, b);
    }
  }
  std::sort(touching.begin(), touching.end());
  touching.erase(std::unique(touching.begin(), touching.end()), touching.end());
}

// Region growing stops wherever the running plane has drifted from the next facet's, so one face
// of the object can end as several patches side by side (a staircase band across it, a hole's rim).
// Neighbouring patches are united while their mean normals are within the flatness tolerance and
// each one's centroid lies within the distance tolerance of the other's plane: largest pair first,
// the union's plane formed anew, until no pair qualifies.
void merge_coplanar(const Facets& f, const std::vector<Eigen::Vector3d>& normal, const Adjacency& adj,
                    const std::vector<int>& grown, double cos_tol, double distance_tol, UnionFind& joined) {
  std::vector<PlaneSums> planes;
  std::vector<std::pair<int, int>> touching;
  patch_planes(f, normal, adj, grown, joined, planes, touching);
  auto coplanar = [&](const PlaneSums& a, const PlaneSums& b) {
    const Eigen::Vector3d na = a.normal(), nb = b.normal(), ca = a.centroid(), cb = b.centroid();
    return na.dot(nb) >= cos_tol && std::abs(na.dot(cb - ca)) < distance_tol && std::abs(nb.dot(ca - cb)) < distance_tol;
  };
  // Pairs by their joint area, largest first (ties by the pair): the big faces form before their fringes.
  std::vector<std::pair<double, std::pair<int, int>>> order;
  order.reserve(touching.size());
  for (const auto& pr : touching) order.push_back({-(planes[size_t(pr.first)].area + planes[size_t(pr.second)].area), pr});
  std::sort(order.begin(), order.end());
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [key, pr] : order) {
      const int a = joined.find(pr.first), b = joined.find(pr.second);
      if (a == b || !coplanar(planes[size_t(a)], planes[size_t(b)])) continue;
      const int root = std::min(a, b), other = std::max(a, b);
      joined.parent[size_t(other)] = root;
      planes[size_t(root)].add(planes[size_t(other)]);
      changed = true;
    }
  }
}

// What is left beside a face's patch after merging is a fringe: the rounded rim along an edge
// (the beam grid bends the surface there by 15-25 degrees over a cell), a few staircase facets. A
// patch is a fringe when a neighbour whose plane it fits (normals within absorb_deg, centroid within
// distance_tol of that plane) is at least absorb_ratio times its area and at least absorb_area, or
// when it is under absorb_area itself and such a neighbour is not. Each fringe joins the best
// fitting of those neighbours that are not fringes themselves, so a face's patch reaches its edges.
// Decided on the planes before any fringe joins: any order, the same result.
void absorb_fringes(const Facets& f, const std::vector<Eigen::Vector3d>& normal, const Adjacency& adj,
                    const std::vector<int>& grown, double absorb_area, double absorb_ratio, double cos_absorb,
                    double distance_tol, UnionFind& joined) {
  std::vector<PlaneSums> planes;
  std::vector<std::pair<int, int>> touching;
  patch_planes(f, normal, adj, grown, joined, planes, touching);
  auto fits = [&](int p, int q) {  // p's plane fits q's closely enough to join it
    const Eigen::Vector3d nq = planes[size_t(q)].normal();
    return nq.dot(planes[size_t(p)].normal()) >= cos_absorb &&
           std::abs(nq.dot(planes[size_t(p)].centroid() - planes[size_t(q)].centroid())) < distance_tol;
  };
  auto host_for = [&](int p, int q) {  // q could take p in
    const double ap = planes[size_t(p)].area, aq = planes[size_t(q)].area;
    return aq >= absorb_area && (aq >= absorb_ratio * ap || ap < absorb_area) && fits(p, q);
  };
  std::vector<char> fringe(planes.size(), 0);
  for (const auto& [a, b] : touching) {
    if (host_for(a, b)) fringe[size_t(a)] = 1;
    if (host_for(b, a)) fringe[size_t(b)] = 1;
  }
  std::vector<int> best(planes.size(), -1);
  std::vector<double> best_cos(planes.size(), -2.0);
  auto consider = [&](int p, int q) {
    if (!fringe[size_t(p)] || fringe[size_t(q)] || !host_for(p, q)) return;
    const double c = planes[size_t(q)].normal().dot(planes[size_t(p)].normal());
    if (c > best_cos[size_t(p)] || (c == best_cos[size_t(p)] && q < best[size_t(p)])) {
      best_cos[size_t(p)] = c;
      best[size_t(p)] = q;
    }
  };
  for (const auto& [a, b] : touching) {
    consider(a, b);
    consider(b, a);
  }
  for (size_t p = 0; p < best.size(); ++p)
    if (best[p] >= 0) joined.parent[p] = best[p];  // best[p] is a root that joins nothing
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
  const std::vector<Eigen::Vector3d> normal =
      filtered_normals(f, adj, s.normal_filter_iterations, s.normal_filter_sigma_deg);
  // Seeds largest facet first (ties by index).
  const std::vector<int> seeds = largest_first(f.area);
  std::vector<int> grown(size_t(n), -1);
  const int count = grow_patches(f, normal, adj, seeds, cos_tol, s.distance_tol, grown);
  UnionFind joined(count);
  if (s.merge) merge_coplanar(f, normal, adj, grown, cos_tol, s.distance_tol, joined);
  if (s.absorb_area > 0)
    absorb_fringes(f, normal, adj, grown, s.absorb_area, s.absorb_ratio,
                   std::cos(s.absorb_deg * std::numbers::pi / 180.0), s.distance_tol, joined);
  // Labels 0, 1, ... in the order the seeds first reach each patch.
  std::vector<int> relabel(size_t(count), -1);
  int patches = 0;
  for (int seed : seeds) {
    const int root = joined.find(grown[size_t(seed)]);
    if (relabel[size_t(root)] < 0) relabel[size_t(root)] = patches++;
  }
  for (int i = 0; i < n; ++i) labels[size_t(i)] = relabel[size_t(joined.find(grown[size_t(i)]))];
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
