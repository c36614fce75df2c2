// Closed solids for the simulated objects, each built from convex pieces so that the physics
// judge (MuJoCo collides convex geoms only) holds exactly the solid the renderer draws: prisms of
// convex polygons, and lofts through rings of points (solids of revolution, swept tubes).
#pragma once

#include <string>
#include <vector>

#include "engine/core/mesh.hpp"
#include "engine/core/pose.hpp"

namespace beamgrasp::sim {

using ConvexPart = std::vector<Eigen::Vector3d>;  // points whose convex hull is one part, object mm
using Polygon = std::vector<Eigen::Vector2d>;     // convex, counter-clockwise seen from +z

struct SimObject {
  std::string name;
  TriangleMesh mesh;                   // object coordinates, mm, base at z = 0 (closed components)
  std::vector<ConvexPart> parts;       // their union is the solid (exact for the procedural shapes)
  bool exact_parts = true;             // false: a voxel decomposition of a mesh file
};

// A closed prism: the polygon at z0 and z1 (vertices, fans on both caps), placed by `where`.
TriangleMesh prism(const Polygon& poly, double z0, double z1, const Pose& where = Pose::Identity());
Polygon rectangle(double sx, double sy, double cx = 0, double cy = 0);
Polygon regular(int n, double r, double phase = 0);
// A rectangle sx x sy whose corners are quarter circles of radius r (n points a quarter).
Polygon rounded_rectangle(double sx, double sy, double r, int n = 6);

// A closed loft through rings of equal size (each ring a closed loop, rings in order, the first
// and last capped by fans). Its parts are the hulls of consecutive rings: exact where each such
// pair spans a convex piece (a solid of revolution with a convex cross-section per step, a tube).
struct Loft {
  TriangleMesh mesh;
  std::vector<ConvexPart> parts;
};
Loft loft(const std::vector<std::vector<Eigen::Vector3d>>& rings);
// A solid of revolution about z: profile points (radius, z) from the bottom up, n points a ring;
// a radius of 0 closes the end.
Loft revolve(const std::vector<Eigen::Vector2d>& radius_z, int n = 48);

// An object made of convex closed pieces: its mesh is their meshes together (overlapping where
// they join, as the bracket's plates do), its parts their vertices.
struct Builder {
  SimObject o;
  explicit Builder(std::string name) { o.name = std::move(name); }
  void add(const TriangleMesh& part) {
    append_mesh(o.mesh, part);
    o.parts.push_back(part.vertices);
  }
  void add(const Loft& l) {
    append_mesh(o.mesh, l.mesh);
    o.parts.insert(o.parts.end(), l.parts.begin(), l.parts.end());
  }
};

}  // namespace beamgrasp::sim
