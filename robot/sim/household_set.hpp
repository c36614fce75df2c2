// Household-like objects at the gripper's scale, for evaluating the pick on what a home or a
// warehouse puts in front of the arm: a can, a bottle, a mug, a carton (a box in any resting pose),
// a soap bar, scissors and a wrench lying flat (thin parts), a banana and a cordless drill. Each is
// procedural, closed, and made of convex pieces, so the physics judge holds what is drawn.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "robot/sim/solids.hpp"

namespace beamgrasp::sim {

// can, bottle, mug, carton, soap, scissors, wrench, banana, drill.
std::vector<std::string> household_set_names();

// The named household object, or nothing when `name` is not one.
std::optional<SimObject> household_object(const std::string& name);

}  // namespace beamgrasp::sim
