#include "engine/grasp/common_area.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "engine/grasp/triangle_overlap.hpp"

namespace beamgrasp {

namespace {

// The triangles of a patch projected onto the plane spanned by (u, w), with their bounding boxes;
// degenerate ones (under 1e-9 mm^2) dropped.
struct ProjectedPatch {
  std::vector<std::array<Eigen::Vector2d, 3>> triangles;
  std::vector<Eigen::Vector4d> boxes;  // (min u, min w, max u, max w)
};

ProjectedPatch project_patch(const TriangleMesh& mesh, const Patch& patch, const Eigen::Vector3d& u,
                             const Eigen::Vector3d& w) {
  ProjectedPatch out;
  out.triangles.reserve(patch.facets.size());
  out.boxes.reserve(patch.facets.size());
  for (int f : patch.facets) {
    const auto& t = mesh.triangles[f];
    std::array<Eigen::Vector2d, 3> q;
    for (int k = 0; k < 3; ++k) q[size_t(k)] = Eigen::Vector2d(mesh.vertices[t[k]].dot(u), mesh.vertices[t[k]].dot(w));
    if (std::abs(signed_triangle_area(q.data())) <= 1e-9) continue;
    out.triangles.push_back(q);
    out.boxes.emplace_back(std::min({q[0].x(), q[1].x(), q[2].x()}), std::min({q[0].y(), q[1].y(), q[2].y()}),
                           std::max({q[0].x(), q[1].x(), q[2].x()}), std::max({q[0].y(), q[1].y(), q[2].y()}));
  }
  return out;
}

// Both patches projected, and b's sweep order: by_u[r] is the r-th of b's triangles by least u,
// starts[r] its least u; widest, b's widest triangle along u.
struct Sweep {
  ProjectedPatch pa, pb;
  std::vector<int> by_u;
  std::vector<double> starts;
  double widest = 0;
};

Sweep sweep_of(const TriangleMesh& mesh, const Patch& a, const Patch& b, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
  Sweep s{project_patch(mesh, a, u, w), project_patch(mesh, b, u, w), {}, {}, 0.0};
  s.by_u.resize(s.pb.triangles.size());
  for (size_t j = 0; j < s.by_u.size(); ++j) s.by_u[j] = int(j);
  std::sort(s.by_u.begin(), s.by_u.end(), [&](int i, int j) { return s.pb.boxes[size_t(i)][0] < s.pb.boxes[size_t(j)][0]; });
  for (const auto& bx : s.pb.boxes) s.widest = std::max(s.widest, bx[2] - bx[0]);
  s.starts.resize(s.by_u.size());
  for (size_t j = 0; j < s.by_u.size(); ++j) s.starts[j] = s.pb.boxes[size_t(s.by_u[j])][0];
  return s;
}

// The sweep's test for the b triangle of rank r against a's box ba (the strip, then the boxes).
bool sweep_takes(const Sweep& s, const Eigen::Vector4d& ba, size_t r) {
  if (!(s.starts[r] >= ba[0] - s.widest) || s.starts[r] > ba[2]) return false;
  const Eigen::Vector4d& bb = s.pb.boxes[size_t(s.by_u[r])];
  return !(bb[2] < ba[0] || bb[1] > ba[3] || bb[3] < ba[1]);
}

}  // namespace

double common_projected_area_ref(const TriangleMesh& mesh, const Patch& a, const Patch& b, const Eigen::Vector3d& axis) {
  const Sweep s = sweep_of(mesh, a, b, axis);
  double area = 0;
  for (size_t i = 0; i < s.pa.triangles.size(); ++i) {
    const Eigen::Vector4d& ba = s.pa.boxes[i];
    for (auto it = std::lower_bound(s.starts.begin(), s.starts.end(), ba[0] - s.widest);
         it != s.starts.end() && *it <= ba[2]; ++it) {
      const size_t r = size_t(it - s.starts.begin());
      if (!sweep_takes(s, ba, r)) continue;
      area += triangle_overlap_area(s.pa.triangles[i].data(), s.pb.triangles[size_t(s.by_u[r])].data());
    }
  }
  return area;
}

double common_projected_area(const TriangleMesh& mesh, const Patch& a, const Patch& b, const Eigen::Vector3d& axis) {
  const Sweep s = sweep_of(mesh, a, b, axis);
  const size_t n = s.by_u.size();
  if (n == 0 || s.pa.triangles.empty()) return 0.0;
  // The grid over b's boxes (by rank), its cell about a mean triangle's extent, at most ~4 cells a
  // triangle; each triangle listed in every cell its box covers (compressed rows).
  Eigen::Vector2d lo(s.pb.boxes[0][0], s.pb.boxes[0][1]), hi(s.pb.boxes[0][2], s.pb.boxes[0][3]);
  double extent = 0;
  for (const Eigen::Vector4d& bb : s.pb.boxes) {
    lo = lo.cwiseMin(Eigen::Vector2d(bb[0], bb[1]));
    hi = hi.cwiseMax(Eigen::Vector2d(bb[2], bb[3]));
    extent += (bb[2] - bb[0]) + (bb[3] - bb[1]);
  }
  double cell = std::max(extent / double(2 * n), 1e-9);
  const double max_cells = 4.0 * double(n) + 16.0;
  auto cells_along = [&](double span) { return std::max(1.0, std::ceil(span / cell)); };
  while (cells_along(hi.x() - lo.x()) * cells_along(hi.y() - lo.y()) > max_cells) cell *= 1.5;
  const int nu = int(cells_along(hi.x() - lo.x())), nw = int(cells_along(hi.y() - lo.y()));
  auto cell_u = [&](double v) { return std::clamp(int(std::floor((v - lo.x()) / cell)), 0, nu - 1); };
  auto cell_w = [&](double v) { return std::clamp(int(std::floor((v - lo.y()) / cell)), 0, nw - 1); };
  std::vector<int> first(size_t(nu) * nw + 1, 0);
  auto each_cell = [&](const Eigen::Vector4d& bb, auto&& visit) {
    const int u0 = cell_u(bb[0]), u1 = cell_u(bb[2]), w0 = cell_w(bb[1]), w1 = cell_w(bb[3]);
    for (int cw = w0; cw <= w1; ++cw)
      for (int cu = u0; cu <= u1; ++cu) visit(size_t(cw) * nu + size_t(cu));
  };
  for (size_t r = 0; r < n; ++r) each_cell(s.pb.boxes[size_t(s.by_u[r])], [&](size_t c) { ++first[c + 1]; });
  for (size_t c = 0; c + 1 < first.size(); ++c) first[c + 1] += first[c];
  std::vector<int> listed(size_t(first.back()));
  {
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (size_t r = 0; r < n; ++r)
      each_cell(s.pb.boxes[size_t(s.by_u[r])], [&](size_t c) { listed[size_t(fill[c]++)] = int(r); });
  }
  // Each a triangle on every core: the ranks its cells list (once each), kept by the sweep's test,
  // in rank order, and their overlaps (the clipping is the cost); then the overlaps summed in a's
  // order, each triangle's in rank order: the sweep's additions one by one, so its sum exactly.
  const size_t na = s.pa.triangles.size();
  std::vector<std::vector<double>> overlaps(na);
  tbb::enumerable_thread_specific<std::vector<int>> seen_by_thread(n, -1);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, na, 512), [&](const tbb::blocked_range<size_t>& block) {
    std::vector<int>& seen = seen_by_thread.local();  // stamped with a's index: unique across threads
    std::vector<int> ranks;
    for (size_t i = block.begin(); i < block.end(); ++i) {
      const Eigen::Vector4d& ba = s.pa.boxes[i];
      if (ba[2] < lo.x() || ba[0] > hi.x() || ba[3] < lo.y() || ba[1] > hi.y()) continue;
      ranks.clear();
      each_cell(ba, [&](size_t c) {
        for (int k = first[c]; k < first[c + 1]; ++k) {
          const int r = listed[size_t(k)];
          if (seen[size_t(r)] == int(i)) continue;
          seen[size_t(r)] = int(i);
          if (sweep_takes(s, ba, size_t(r))) ranks.push_back(r);
        }
      });
      std::sort(ranks.begin(), ranks.end());
      overlaps[i].reserve(ranks.size());
      for (int r : ranks)
        overlaps[i].push_back(triangle_overlap_area(s.pa.triangles[i].data(), s.pb.triangles[size_t(s.by_u[size_t(r)])].data()));
    }
  });
  double area = 0;
  for (const std::vector<double>& of_triangle : overlaps)
    for (double o : of_triangle) area += o;
  return area;
}

}  // namespace beamgrasp
