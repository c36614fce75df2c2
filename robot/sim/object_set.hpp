// Objects for evaluating the whole cycle: the paper's hex nut and bracket, an object set of our
// own (simple machined and moulded shapes a 60 mm gripper can take), and any closed mesh file,
// each with the convex parts the physics simulation collides (MuJoCo collides convex geoms only).
#pragma once

#include <string>
#include <vector>

#include "engine/core/mesh.hpp"
#include "robot/sim/solids.hpp"

namespace beamgrasp::sim {


// The evaluation set beyond the nut and the bracket, by name: cylinder, box, tall-box, wedge,
// t-profile, ring, plate, star, gear, hex-prism.
std::vector<std::string> object_set_names();

// "hexnut", "bracket", a name of the object set, or a mesh file (PLY, STL, OBJ; mm; throws
// InputError naming it, and for an unknown name).
SimObject sim_object(const std::string& name);
// That a mesh from a file can stand on the simulated table: a closed solid (it encloses a volume;
// a flat square or one open triangle does not) between 1 mm and 1 m across.
// InputError naming `name` and what is wrong.
void check_simulated_object(const TriangleMesh& mesh, const std::string& name);

// A sound convex decomposition of a closed mesh: each connected component that is convex is one
// part; any other is cut into boxes of voxels (`voxel_mm`) whose centres lie inside it, merged
// into as few boxes as a greedy sweep finds. The union is within half a voxel of the solid.
std::vector<ConvexPart> decompose_convex(const TriangleMesh& mesh, double voxel_mm = 1.0);

}  // namespace beamgrasp::sim
