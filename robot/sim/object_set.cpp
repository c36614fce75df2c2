#include "robot/sim/object_set.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "base/error.hpp"
#include "engine/core/printable_text.hpp"
#include "engine/core/raycast.hpp"
#include "io/mesh_io.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/household_set.hpp"
#include "robot/sim/solids.hpp"

namespace beamgrasp::sim {

namespace {

using std::numbers::pi;
// Parts of a solid lofted around the z axis of `frame` with a hole (the nut, the bracket's plates,
// the ring): every vertex lies at one of a shared set of angles, so the vertices at two
// consecutive angles span one convex sector (the hole's chord, the outer profile, the faces).
std::vector<ConvexPart> sectors(const TriangleMesh& mesh, const Pose& frame_from_object = Pose::Identity()) {
  std::map<long long, std::vector<Eigen::Vector3d>> by_angle;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d q = transform_point(frame_from_object, v);
    const long long key = std::llround(std::atan2(q.y(), q.x()) * 1e7);
    by_angle[key].push_back(v);
  }
  std::vector<ConvexPart> parts;
  for (auto it = by_angle.begin(); it != by_angle.end(); ++it) {
    auto next = std::next(it);
    if (next == by_angle.end()) next = by_angle.begin();
    ConvexPart p = it->second;
    p.insert(p.end(), next->second.begin(), next->second.end());
    parts.push_back(std::move(p));
  }
  return parts;
}

SimObject ring() {
  SimObject o{"ring", {}, {}, true};
  const int n = 64;
  const double ro = 22, ri = 15, h = 12;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * pi * i / n, b = 2 * pi * (i + 1) / n;
    const Polygon sector{{ri * std::cos(a), ri * std::sin(a)}, {ro * std::cos(a), ro * std::sin(a)},
                         {ro * std::cos(b), ro * std::sin(b)}, {ri * std::cos(b), ri * std::sin(b)}};
    o.parts.push_back(prism(sector, 0, h).vertices);
  }
  // The mesh as one closed solid (no internal faces between sectors).
  TriangleMesh& m = o.mesh;
  auto ring_pts = [&](double r, double z) {
    for (int i = 0; i < n; ++i) m.vertices.emplace_back(r * std::cos(2 * pi * i / n), r * std::sin(2 * pi * i / n), z);
  };
  ring_pts(ro, 0);
  ring_pts(ro, h);
  ring_pts(ri, 0);
  ring_pts(ri, h);
  const int OB = 0, OT = n, IB = 2 * n, IT = 3 * n;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.emplace_back(OB + i, OB + j, OT + j);  // outer wall
    m.triangles.emplace_back(OB + i, OT + j, OT + i);
    m.triangles.emplace_back(IB + i, IT + j, IB + j);  // inner wall, towards the axis
    m.triangles.emplace_back(IB + i, IT + i, IT + j);
    m.triangles.emplace_back(OT + i, OT + j, IT + j);  // top
    m.triangles.emplace_back(OT + i, IT + j, IT + i);
    m.triangles.emplace_back(OB + i, IB + j, OB + j);  // bottom
    m.triangles.emplace_back(OB + i, IB + i, IB + j);
  }
  return o;
}

SimObject star() {
  // Five points, outer radius 26 mm, inner 11 mm, 15 mm high: a pentagon core and five
  // triangular points, each sunk 0.2 mm into the core.
  Builder b("star");
  const double ro = 26, ri = 11, h = 15;
  const Polygon core = regular(5, ri, pi / 2 + pi / 5);
  b.add(prism(core, 0, h));
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector2d tip(ro * std::cos(pi / 2 + 2 * pi * k / 5), ro * std::sin(pi / 2 + 2 * pi * k / 5));
    const Eigen::Vector2d a = core[size_t((k + 4) % 5)], c = core[size_t(k)];
    const Eigen::Vector2d in = -0.2 * tip.normalized();
    b.add(prism({c + in, a + in, tip}, 0, h));
  }
  return b.o;
}

SimObject gear() {
  // A 36 mm disc, 10 mm thick, with 12 teeth 4 mm long and 4 mm wide, each sunk 0.5 mm into it.
  Builder b("gear");
  const double r = 18, h = 10;
  b.add(prism(regular(48, r), 0, h));
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * pi * k / 12;
    Eigen::Matrix3d rot;
    rot = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ());
    b.add(prism(rectangle(4.5, 4, r + 2 - 0.25, 0), 0, h, make_pose(rot, Eigen::Vector3d::Zero())));
  }
  return b.o;
}

SimObject t_profile() {
  // An upright T: a 6 x 24 web standing on the table under a 40 x 6 flange, 40 mm long (y).
  Builder b("t-profile");
  b.add(prism(rectangle(6, 40), 0, 24));
  b.add(prism(rectangle(40, 40), 23.9, 29.9));
  return b.o;
}

SimObject wedge() {
  // A 30 mm base, 25 mm high triangle (one vertical face), extruded 45 mm along y.
  Builder b("wedge");
  const Polygon side{{-15, 0}, {15, 0}, {-15, 25}};  // in x-z
  Eigen::Matrix3d r;
  r = Eigen::AngleAxisd(pi / 2, Eigen::Vector3d::UnitX());  // (x, y, z) -> (x, -z, y)
  b.add(prism(side, -22.5, 22.5, make_pose(r, Eigen::Vector3d::Zero())));
  return b.o;
}

SimObject single(const std::string& name, const TriangleMesh& m) {
  SimObject o{name, m, {m.vertices}, true};
  return o;
}

}  // namespace

std::vector<std::string> object_set_names() {
  return {"cylinder", "box", "tall-box", "wedge", "t-profile", "ring", "plate", "star", "gear", "hex-prism"};
}

SimObject sim_object(const std::string& name) {
  if (name == "hexnut") {
    SimObject o{name, make_hex_nut(), {}, true};
    o.parts = sectors(o.mesh);
    return o;
  }
  if (name == "bracket") {
    // Two plates with holes: each lofted around its hole's axis.
    SimObject o{name, make_bracket(), {}, true};
    TriangleMesh base, upright;
    const size_t half = o.mesh.vertices.size() / 2;
    base.vertices.assign(o.mesh.vertices.begin(), o.mesh.vertices.begin() + long(half));
    upright.vertices.assign(o.mesh.vertices.begin() + long(half), o.mesh.vertices.end());
    o.parts = sectors(base);
    Eigen::Matrix3d r;
    r = Eigen::AngleAxisd(pi / 2, Eigen::Vector3d::UnitX());
    const Pose object_from_plate = make_pose(r, Eigen::Vector3d(0, -12, 3 - 0.1 + 15));
    for (auto& p : sectors(upright, rigid_inverse(object_from_plate))) o.parts.push_back(std::move(p));
    return o;
  }
  if (name == "cylinder") return single(name, prism(regular(48, 18), 0, 40));
  if (name == "box") return single(name, prism(rectangle(50, 32), 0, 20));
  if (name == "tall-box") return single(name, prism(rectangle(26, 30), 0, 55));
  if (name == "plate") return single(name, prism(rectangle(50, 36), 0, 5));
  if (name == "hex-prism") return single(name, make_hex_prism(24, 30));
  if (name == "wedge") return wedge();
  if (std::optional<SimObject> o = household_object(name)) return *o;
  if (name == "t-profile") return t_profile();
  if (name == "ring") return ring();
  if (name == "star") return star();
  if (name == "gear") return gear();
  const std::string ext = name.size() > 4 ? name.substr(name.size() - 4) : "";
  if (ext != ".ply" && ext != ".stl" && ext != ".obj" && ext != ".PLY" && ext != ".STL" && ext != ".OBJ") {
    std::string known = "hexnut, bracket";
    for (const auto& n : object_set_names()) known += ", " + n;
    for (const auto& n : household_set_names()) known += ", " + n;
    throw InputError("object '" + name + "'", "not a known object (" + known + ") nor a mesh file (.ply, .stl, .obj)");
  }
  SimObject o{name, io::read_mesh(name), {}, false};
  check_simulated_object(o.mesh, name);
  o.parts = decompose_convex(o.mesh);
  o.exact_parts = o.parts.size() == 1;
  return o;
}

void check_simulated_object(const TriangleMesh& mesh, const std::string& name) {
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d size = hi - lo;
  constexpr double kLargest = 1000.0;  // mm: past a metre the mesh is not in mm
  const auto mm = [](double x) { return number_text(x) + " mm"; };
  if (size.maxCoeff() < 1.0)
    throw InputError(name, "the object is " + mm(size.maxCoeff()) + " across: under 1 mm, too small for the rig to see");
  if (size.maxCoeff() > kLargest)
    throw InputError(name, "the object is " + mm(size.maxCoeff()) + " across: over " + mm(kLargest) +
                               " (the mesh's unit must be mm)");
  // A closed mesh encloses its volume; a flat square or a lone triangle encloses none.
  const double volume = std::abs(mesh_volume(mesh));
  if (size.minCoeff() < 0.1 || volume < 0.5)
    throw InputError(name, "the mesh encloses " + number_text(volume) + " mm^3 in a box of " + mm(size.x()) + " x " +
                               mm(size.y()) + " x " + mm(size.z()) + ": not a closed solid (flat, open or degenerate)");
}

namespace {

// Convex: every vertex on the inner side of every facet's plane (within tol).
bool is_convex(const TriangleMesh& c, double tol) {
  for (const auto& t : c.triangles) {
    const Eigen::Vector3d &a = c.vertices[size_t(t[0])], &b = c.vertices[size_t(t[1])], &cc = c.vertices[size_t(t[2])];
    const Eigen::Vector3d n = (b - a).cross(cc - a);
    if (n.norm() < 1e-12) continue;
    for (const auto& v : c.vertices)
      if (n.normalized().dot(v - a) > tol) return false;
  }
  return true;
}

// The voxels of the box (lo, n voxels a side) whose centres are inside the closed mesh: the parity
// of crossings along +z, one ray per column. Indexed (z * n.y + j) * n.x + i.
std::vector<char> inside_voxels(const TriangleMesh& c, const Eigen::Vector3d& lo, const Eigen::Vector3i& n,
                                double voxel_mm) {
  RayScene scene;
  scene.add_mesh(c, 1);
  scene.commit();
  std::vector<char> filled(size_t(n.x()) * n.y() * n.z(), 0);
  for (int j = 0; j < n.y(); ++j)
    for (int i = 0; i < n.x(); ++i) {
      const Eigen::Vector3d o(lo.x() + (i + 0.5) * voxel_mm, lo.y() + (j + 0.5) * voxel_mm, lo.z() - 1.0);
      std::vector<double> hits;
      double t0 = 0;
      for (int guard = 0; guard < 1000; ++guard) {
        const RayHit h = scene.intersect(o, Eigen::Vector3d::UnitZ(), t0, 1e9);
        if (!h.hit) break;
        hits.push_back(h.t);
        t0 = h.t + 1e-7;
      }
      for (size_t k = 0; k + 1 < hits.size(); k += 2)
        for (int z = 0; z < n.z(); ++z) {
          const double zc = lo.z() - o.z() + (z + 0.5) * voxel_mm;
          if (zc > hits[k] && zc < hits[k + 1]) filled[(size_t(z) * n.y() + j) * n.x() + i] = 1;
        }
    }
  return filled;
}

// The filled voxels merged greedily into boxes: runs along x, extended over y while the next row
// has the same run, then over z likewise. Each box as its 8 corners.
void merge_into_boxes(std::vector<char>& filled, const Eigen::Vector3d& lo, const Eigen::Vector3i& n, double voxel_mm,
                      std::vector<ConvexPart>& parts) {
  auto at = [&](int i, int j, int z) -> char& { return filled[(size_t(z) * n.y() + j) * n.x() + i]; };
  for (int z = 0; z < n.z(); ++z)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        if (!at(i, j, z)) continue;
        int i1 = i;
        while (i1 + 1 < n.x() && at(i1 + 1, j, z)) ++i1;
        auto row_full = [&](int jj, int zz) {
          for (int ii = i; ii <= i1; ++ii)
            if (!at(ii, jj, zz)) return false;
          return true;
        };
        int j1 = j;
        while (j1 + 1 < n.y() && row_full(j1 + 1, z)) ++j1;
        int z1 = z;
        auto layer_full = [&](int zz) {
          for (int jj = j; jj <= j1; ++jj)
            if (!row_full(jj, zz)) return false;
          return true;
        };
        while (z1 + 1 < n.z() && layer_full(z1 + 1)) ++z1;
        for (int zz = z; zz <= z1; ++zz)
          for (int jj = j; jj <= j1; ++jj)
            for (int ii = i; ii <= i1; ++ii) at(ii, jj, zz) = 0;
        ConvexPart box;
        for (int k = 0; k < 8; ++k)
          box.emplace_back(lo.x() + (k & 1 ? i1 + 1 : i) * voxel_mm, lo.y() + (k & 2 ? j1 + 1 : j) * voxel_mm,
                           lo.z() + (k & 4 ? z1 + 1 : z) * voxel_mm);
        parts.push_back(std::move(box));
      }
}

}  // namespace

std::vector<ConvexPart> decompose_convex(const TriangleMesh& mesh, double voxel_mm) {
  std::vector<ConvexPart> parts;
  // Each connected component (engine/core/raycast.hpp), in the order its first triangle comes.
  for (const TriangleMesh& c : connected_components(mesh)) {
    Eigen::Vector3d lo, hi;
    mesh_bounds(c, lo, hi);
    if (is_convex(c, 1e-6 * (hi - lo).norm() + 1e-9)) {
      parts.push_back(c.vertices);
      continue;
    }
    const Eigen::Vector3i n = ((hi - lo) / voxel_mm).array().ceil().cast<int>().max(1);
    std::vector<char> filled = inside_voxels(c, lo, n, voxel_mm);
    merge_into_boxes(filled, lo, n, voxel_mm, parts);
  }
  return parts;
}

}  // namespace beamgrasp::sim
