#include "engine/grasp/patch_cast.hpp"

#include <algorithm>
#include <cmath>

namespace beamgrasp {

namespace {

// The nearest hit with t > 0 among facets [begin, end), taken in order.
std::optional<PatchHit> cast_on_facets(const TriangleMesh& mesh, const int* begin, const int* end,
                                       const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  std::optional<PatchHit> best;
  for (const int* f = begin; f != end; ++f) {
    const std::optional<double> dist = cast_on_facet(mesh, *f, o, d);
    if (dist && *dist > 0 && (!best || *dist < best->t)) best = PatchHit{*dist, *f};
  }
  return best;
}

}  // namespace

std::optional<double> cast_on_facet(const TriangleMesh& mesh, int facet, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const auto& t = mesh.triangles[size_t(facet)];
  const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
  const Eigen::Vector3d e1 = b - a, e2 = c - a, pv = d.cross(e2);
  const double det = e1.dot(pv);
  if (std::abs(det) < 1e-12) return std::nullopt;
  const Eigen::Vector3d tv = o - a;
  const double u = tv.dot(pv) / det;
  if (u < 0 || u > 1) return std::nullopt;
  const Eigen::Vector3d qv = tv.cross(e1);
  const double v = d.dot(qv) / det;
  if (v < 0 || u + v > 1) return std::nullopt;
  return e2.dot(qv) / det;
}

std::optional<PatchHit> cast_on_patch(const TriangleMesh& mesh, const Patch& patch, const Eigen::Vector3d& o,
                                      const Eigen::Vector3d& d) {
  return cast_on_facets(mesh, patch.facets.data(), patch.facets.data() + patch.facets.size(), o, d);
}

PatchAlongAxis::PatchAlongAxis(const TriangleMesh& mesh, const Patch& patch, const Eigen::Vector3d& y)
    : u_(y.unitOrthogonal()), w_(y.cross(u_)) {
  std::vector<Eigen::Vector4d> boxes;  // (min u, min w, max u, max w), kSlack wider
  boxes.reserve(patch.facets.size());
  lo_ = Eigen::Vector2d(1e300, 1e300);
  Eigen::Vector2d hi(-1e300, -1e300);
  for (int f : patch.facets) {
    Eigen::Vector4d b(1e300, 1e300, -1e300, -1e300);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = mesh.vertices[mesh.triangles[size_t(f)][k]];
      const double pu = p.dot(u_), pw = p.dot(w_);
      b = Eigen::Vector4d(std::min(b[0], pu), std::min(b[1], pw), std::max(b[2], pu), std::max(b[3], pw));
    }
    b += Eigen::Vector4d(-kSlack, -kSlack, kSlack, kSlack);
    boxes.push_back(b);
    lo_ = lo_.cwiseMin(b.head<2>());
    hi = hi.cwiseMax(b.tail<2>());
  }
  if (boxes.empty()) return;
  // About 4 facets a cell: the patch's box area over its count, at least 0.5 mm, at most 500 cells a side.
  const Eigen::Vector2d extent = hi - lo_;
  cell_ = std::max({0.5, std::sqrt(std::max(extent.x() * extent.y(), 1e-6) * 4.0 / double(boxes.size())),
                    extent.x() / 500, extent.y() / 500});
  nu_ = int(extent.x() / cell_) + 1;
  nw_ = int(extent.y() / cell_) + 1;
  // Each facet listed in every cell its box meets, cells as compressed rows, facets in patch order.
  std::vector<int> next(size_t(nu_) * nw_ + 1, 0);
  auto each_cell = [&](const Eigen::Vector4d& b, auto&& visit) {
    for (int iw = row(b[1]); iw <= row(b[3]); ++iw)
      for (int iu = column(b[0]); iu <= column(b[2]); ++iu) visit(size_t(iw) * nu_ + size_t(iu));
  };
  for (const Eigen::Vector4d& b : boxes) each_cell(b, [&](size_t c) { ++next[c + 1]; });
  for (size_t c = 1; c < next.size(); ++c) next[c] += next[c - 1];
  first_ = next;
  facets_.resize(size_t(next.back()));
  for (size_t i = 0; i < boxes.size(); ++i) each_cell(boxes[i], [&](size_t c) { facets_[size_t(next[c]++)] = patch.facets[i]; });
}

int PatchAlongAxis::column(double pu) const { return std::clamp(int(std::floor((pu - lo_.x()) / cell_)), 0, nu_ - 1); }
int PatchAlongAxis::row(double pw) const { return std::clamp(int(std::floor((pw - lo_.y()) / cell_)), 0, nw_ - 1); }

std::optional<PatchHit> PatchAlongAxis::cast(const TriangleMesh& mesh, const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  if (first_.empty()) return std::nullopt;
  const double pu = o.dot(u_), pw = o.dot(w_);
  // Off the grid, off every box (the grid covers them all); NaN fails here too.
  if (!(pu >= lo_.x() && pw >= lo_.y() && pu - lo_.x() <= nu_ * cell_ && pw - lo_.y() <= nw_ * cell_)) return std::nullopt;
  const size_t c = size_t(row(pw)) * nu_ + size_t(column(pu));
  return cast_on_facets(mesh, facets_.data() + first_[c], facets_.data() + first_[c + 1], o, d);
}

}  // namespace beamgrasp
