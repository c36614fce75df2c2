#include "engine/core/mesh.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace beamgrasp {

void append_mesh(TriangleMesh& a, const TriangleMesh& b) {
  const int base = static_cast<int>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) a.triangles.push_back(t + Eigen::Vector3i::Constant(base));
}

TriangleMesh transformed(const TriangleMesh& mesh, const Pose& b_from_a) {
  TriangleMesh out = mesh;
  for (auto& v : out.vertices) v = transform_point(b_from_a, v);
  if (b_from_a.topLeftCorner<3, 3>().determinant() < 0)
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

double mesh_volume(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles)
    six_v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  return six_v / 6.0;
}

std::optional<Eigen::Vector3d> volume_centroid(const TriangleMesh& mesh) {
  double six_v = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // 24 x the first moment
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const double d = a.dot(b.cross(c));  // 6 x the tetrahedron (origin, a, b, c)
    six_v += d;
    moment += d * (a + b + c);           // its centroid is (a + b + c) / 4
  }
  if (!(std::abs(six_v) > 0)) return std::nullopt;  // the ratio holds for either orientation
  return Eigen::Vector3d(moment / (4.0 * six_v));
}

bool mesh_bounds(const TriangleMesh& mesh, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  if (mesh.vertices.empty()) return false;
  lo = hi = mesh.vertices[0];
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return true;
}

bool is_closed_manifold(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return false;
  // Directed edge (a -> b) counts: each must appear once, and its reverse once.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  auto key = [](int a, int b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
           static_cast<std::uint32_t>(b);
  };
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a == b) return false;
      if (++directed[key(a, b)] > 1) return false;
    }
  for (const auto& [k, n] : directed) {
    const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
    if (!directed.count(key(b, a))) return false;
  }
  return true;
}

}  // namespace beamgrasp
