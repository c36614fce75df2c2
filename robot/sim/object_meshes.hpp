// The simulated rig's objects: procedural meshes of the paper's hex nut and bracket, test solids,
// and any closed mesh from a file. All in object coordinates (mm), resting with their base at z = 0.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "engine/core/mesh.hpp"

namespace beamgrasp::sim {

// M20-like nut: 30 mm across flats, 16 mm thick, 20 mm hole, 30-degree chamfers on both faces.
TriangleMesh make_hex_nut(double across_flats = 30.0, double thickness = 16.0, double hole_diameter = 20.0);

// L-bracket: two 40 x 30 x 3 mm plates at 90 degrees, an 8 mm hole through each. Two closed
// components; the vertical plate stands on the horizontal one, sunk 0.1 mm into it.
TriangleMesh make_bracket();

// Axis-aligned box centred on x = y = 0, base at z = 0.
TriangleMesh make_box(double sx, double sy, double sz);
// Hexagonal prism (no hole), across flats `af`, height h, a corner on +x.
TriangleMesh make_hex_prism(double af, double h);
// Icosphere of radius r centred at `centre` (subdivisions: 4 gives 5,120 triangles).
TriangleMesh make_sphere(double r, const Eigen::Vector3d& centre, int subdivisions = 4);

enum class PoseKind { Flat, Tilted, Random };

// World-from-object pose of an object on the table: flat (as modelled); tilted (propped 18 degrees,
// the prop not rendered); random (a stable resting pose, any yaw, within +-20 mm of the origin,
// drawn from `seed`). The pose always lifts the object to rest at z >= 0 touching z = 0.
Pose object_pose(const TriangleMesh& mesh, PoseKind kind, unsigned seed);

// What the command line names: "hexnut", "bracket", or a mesh file (PLY, STL, OBJ; mm; throws
// InputError naming it); "flat", "tilted" or "random" (anything else is "flat"; the CLI checks).
TriangleMesh named_object(const std::string& name);
PoseKind pose_kind(const std::string& name);

}  // namespace beamgrasp::sim
