#include "robot/sim/object_meshes.hpp"

#include "io/mesh_io.hpp"
#include "robot/sim/object_set.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <opencv2/imgproc.hpp>

namespace beamgrasp::sim {

namespace {

using Ring = std::vector<Eigen::Vector3d>;

// A solid between stacked outer rings (bottom to top) and, optionally, a straight hole between
// two inner rings (bottom, top). All rings share the same angles, counter-clockwise from above.
// Without a hole the top and bottom are closed by fans around their centroids.
TriangleMesh loft_solid(const std::vector<Ring>& outer, const Ring* hole_bottom, const Ring* hole_top) {
  TriangleMesh m;
  const int n = static_cast<int>(outer[0].size());
  auto add_ring = [&](const Ring& r) {
    const int base = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), r.begin(), r.end());
    return base;
  };
  std::vector<int> o;
  for (const auto& r : outer) o.push_back(add_ring(r));
  for (size_t k = 0; k + 1 < outer.size(); ++k)
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      const int a = o[k] + i, b = o[k] + j, c = o[k + 1] + j, d = o[k + 1] + i;
      m.triangles.emplace_back(a, b, c);
      m.triangles.emplace_back(a, c, d);
    }
  const int bottom = o.front(), top = o.back();
  if (hole_bottom && hole_top) {
    const int ib = add_ring(*hole_bottom), it = add_ring(*hole_top);
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      m.triangles.emplace_back(top + i, top + j, it + j);  // top annulus, +z
      m.triangles.emplace_back(top + i, it + j, it + i);
      m.triangles.emplace_back(bottom + i, ib + i, ib + j);  // bottom annulus, -z
      m.triangles.emplace_back(bottom + i, ib + j, bottom + j);
      m.triangles.emplace_back(ib + i, it + i, it + j);  // hole wall, towards the axis
      m.triangles.emplace_back(ib + i, it + j, ib + j);
    }
  } else {
    auto centroid = [&](const Ring& r) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& p : r) c += p;
      return Eigen::Vector3d(c / double(r.size()));
    };
    const int ct = static_cast<int>(m.vertices.size());
    m.vertices.push_back(centroid(outer.back()));
    const int cb = ct + 1;
    m.vertices.push_back(centroid(outer.front()));
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      m.triangles.emplace_back(top + i, top + j, ct);
      m.triangles.emplace_back(bottom + j, bottom + i, cb);
    }
  }
  return m;
}

// Radius of a regular hexagon (apothem `a`, a corner at angle 0) at polar angle theta.
double hex_radius(double apothem, double theta) {
  const double sector = std::fmod(theta + 2 * std::numbers::pi, std::numbers::pi / 3.0) - std::numbers::pi / 6.0;  // angle from the flat's normal
  return apothem / std::cos(sector);
}

Ring circle_ring(double r, double z, const std::vector<double>& angles) {
  Ring ring;
  for (double t : angles) ring.emplace_back(r * std::cos(t), r * std::sin(t), z);
  return ring;
}

std::vector<double> uniform_angles(int n) {
  std::vector<double> a(n);
  for (int i = 0; i < n; ++i) a[i] = 2 * std::numbers::pi * i / n;
  return a;
}

// A plate (half sizes hx, hy, thickness t) with a central round hole, in its own frame: centre of
// the hole on the z axis, faces at z = 0 and z = t.
TriangleMesh plate_with_hole(double hx, double hy, double t, double hole_r) {
  std::vector<double> angles = uniform_angles(128);
  const double c = std::atan2(hy, hx);
  for (double corner : {c, std::numbers::pi - c, std::numbers::pi + c, 2 * std::numbers::pi - c}) angles.push_back(corner);
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               angles.end());
  auto rect = [&](double z) {
    Ring r;
    for (double a : angles) {
      const double ca = std::abs(std::cos(a)), sa = std::abs(std::sin(a));
      const double rad = std::min(ca > 1e-12 ? hx / ca : 1e30, sa > 1e-12 ? hy / sa : 1e30);
      r.emplace_back(rad * std::cos(a), rad * std::sin(a), z);
    }
    return r;
  };
  const Ring hb = circle_ring(hole_r, 0, angles), ht = circle_ring(hole_r, t, angles);
  return loft_solid({rect(0), rect(t)}, &hb, &ht);
}

}  // namespace

TriangleMesh make_hex_nut(double across_flats, double thickness, double hole_diameter) {
  const double apothem = across_flats / 2.0;
  const double corner = apothem / std::cos(std::numbers::pi / 6.0);
  // 30-degree chamfer starting on the face at the inscribed circle: the cone reaches the corners
  // after this height.
  const double chamfer_h = (corner - apothem) * std::tan(std::numbers::pi / 6.0);
  const auto angles = uniform_angles(6 * 24);  // corners fall on samples
  auto ring_at = [&](double z) {
    const double from_face = std::min(z, thickness - z);
    const double cone = apothem + from_face / std::tan(std::numbers::pi / 6.0);
    Ring r;
    for (double a : angles) {
      const double rad = std::min(hex_radius(apothem, a), cone);
      r.emplace_back(rad * std::cos(a), rad * std::sin(a), z);
    }
    return r;
  };
  std::vector<Ring> outer;
  const int steps = 4;
  for (int s = 0; s <= steps; ++s) outer.push_back(ring_at(chamfer_h * s / steps));
  for (int s = steps; s >= 0; --s) outer.push_back(ring_at(thickness - chamfer_h * s / steps));
  const Ring hb = circle_ring(hole_diameter / 2, 0, angles), ht = circle_ring(hole_diameter / 2, thickness, angles);
  return loft_solid(outer, &hb, &ht);
}

TriangleMesh make_bracket() {
  const double w = 40, d = 30, t = 3, hole_r = 4;
  // Horizontal plate: x in [-20, 20], y in [-15, 15], z in [0, 3].
  TriangleMesh bracket = plate_with_hole(w / 2, d / 2, t, hole_r);
  // Vertical plate: x in [-20, 20], y in [-15, -12], z in [2.9, 32.9]: it sinks 0.1 mm into the
  // horizontal plate so that no two faces of the components coincide (coincident faces would make
  // crossing counts ambiguous, and a mesh reader would weld the shared corners). Built flat, then
  // stood up by a rotation about x that keeps outward normals outward.
  TriangleMesh vertical = plate_with_hole(w / 2, d / 2, t, hole_r);
  Eigen::Matrix3d r;
  r = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX());  // (x, y, z) -> (x, -z, y)
  append_mesh(bracket, transformed(vertical, make_pose(r, Eigen::Vector3d(0, -d / 2 + t, t - 0.1 + d / 2))));
  return bracket;
}

TriangleMesh make_box(double sx, double sy, double sz) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * sx, (i & 2 ? 0.5 : -0.5) * sy, (i & 4 ? sz : 0.0));
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

TriangleMesh make_hex_prism(double af, double h) {
  const auto angles = uniform_angles(6);
  Ring b, t;
  for (double a : angles) {
    const double rad = hex_radius(af / 2, a);
    b.emplace_back(rad * std::cos(a), rad * std::sin(a), 0);
    t.emplace_back(rad * std::cos(a), rad * std::sin(a), h);
  }
  return loft_solid({b, t}, nullptr, nullptr);
}

TriangleMesh make_sphere(double radius, const Eigen::Vector3d& centre, int subdivisions) {
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  m.vertices = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& v : m.vertices) v.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return mid[key] = static_cast<int>(m.vertices.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& t : m.triangles) {
      const int a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.emplace_back(t[0], a, c);
      next.emplace_back(t[1], b, a);
      next.emplace_back(t[2], c, b);
      next.emplace_back(a, b, c);
    }
    m.triangles = std::move(next);
  }
  for (auto& v : m.vertices) v = centre + radius * v;
  return m;
}

namespace {

// Lifts (or lowers) a rotated object so that its lowest point touches z = 0.
Pose rest_on_table(const TriangleMesh& mesh, const Eigen::Matrix3d& r, const Eigen::Vector2d& xy) {
  double zmin = 1e30;
  for (const auto& v : mesh.vertices) zmin = std::min(zmin, (r * v).z());
  return make_pose(r, Eigen::Vector3d(xy.x(), xy.y(), -zmin));
}

// True when the object, rotated by r, rests stably: its centroid projects inside the convex hull
// of its contact points (those within 0.05 mm of the lowest).
bool is_stable(const TriangleMesh& mesh, const Eigen::Matrix3d& r) {
  double zmin = 1e30;
  for (const auto& v : mesh.vertices) zmin = std::min(zmin, (r * v).z());
  std::vector<cv::Point2f> contacts;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d p = r * v;
    if (p.z() < zmin + 0.05) contacts.emplace_back(float(p.x()), float(p.y()));
  }
  if (contacts.size() < 3) return false;
  std::vector<cv::Point2f> hull;
  cv::convexHull(contacts, hull);
  const Eigen::Vector3d c = r * volume_centroid(mesh).value_or(Eigen::Vector3d::Zero());
  return cv::pointPolygonTest(hull, cv::Point2f(float(c.x()), float(c.y())), true) > 0.5;
}

}  // namespace

Pose object_pose(const TriangleMesh& mesh, PoseKind kind, unsigned seed) {
  // Object coordinates put the base at the origin; centre its footprint on the world origin.
  Eigen::Vector3d lo, hi;
  mesh_bounds(mesh, lo, hi);
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  auto centred = [&](const Eigen::Matrix3d& r, const Eigen::Vector2d& xy) {
    const Eigen::Vector3d c = r * mid;
    return rest_on_table(mesh, r, xy - c.head<2>());
  };
  switch (kind) {
    case PoseKind::Flat:
      return centred(Eigen::Matrix3d::Identity(), Eigen::Vector2d::Zero());
    case PoseKind::Tilted: {
      // Propped 18 degrees about an axis 30 degrees from x, then turned 25 degrees in yaw.
      Eigen::Matrix3d r;
      r = Eigen::AngleAxisd(25 * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(18 * std::numbers::pi / 180, Eigen::Vector3d(std::cos(std::numbers::pi / 6), std::sin(std::numbers::pi / 6), 0));
      return centred(r, Eigen::Vector2d::Zero());
    }
    case PoseKind::Random: {
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> u01(0.0, 1.0);
      // Candidate resting orientations: each object axis pointing down; keep the stable ones.
      std::vector<Eigen::Matrix3d> stable;
      const Eigen::Vector3d downs[6] = {-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                                        Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                        Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY()};
      for (const auto& d : downs) {
        const Eigen::Matrix3d r(Eigen::Quaterniond::FromTwoVectors(d, -Eigen::Vector3d::UnitZ()));
        if (is_stable(mesh, r)) stable.push_back(r);
      }
      if (stable.empty()) stable.push_back(Eigen::Matrix3d::Identity());
      const size_t pick = std::min(stable.size() - 1, size_t(u01(rng) * stable.size()));
      const double yaw = 2 * std::numbers::pi * u01(rng);
      const Eigen::Vector2d xy(-20 + 40 * u01(rng), -20 + 40 * u01(rng));
      const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * stable[pick];
      return centred(r, xy);
    }
  }
  return Pose::Identity();
}

TriangleMesh named_object(const std::string& name) {
  if (name == "hexnut") return make_hex_nut();
  if (name == "bracket") return make_bracket();
  TriangleMesh mesh = io::read_mesh(name);
  check_simulated_object(mesh, name);
  return mesh;
}

PoseKind pose_kind(const std::string& name) {
  return name == "tilted" ? PoseKind::Tilted : name == "random" ? PoseKind::Random : PoseKind::Flat;
}

}  // namespace beamgrasp::sim
