// Other objects beside the one a grasp is planned on (a scene of several, engine/scene/): what
// the open fingers on their way in and the jaws' closing span must clear. The planner checks them
// among its own approach checks (plan_grasp, pad_contact_grasps), so that a grasp a neighbour
// blocks fully open may still come in preshaped to its width, or with its pads seated less deep
// (the tip higher, above a low neighbour), and the search goes on down the pairs until enough
// grasps are clear, instead of dropping the few it planned blind.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace beamgrasp {

struct Gripper;
struct Grasp;
struct PlanSettings;

struct Neighbours {
  std::vector<Eigen::Vector3d> points;  // on the neighbours' surfaces, world mm, closer than a finger is thick
  double clearance_mm = 0;              // the points grown by this all round (the models' width uncertainty)
};

// Why `grasp` cannot be taken among `neighbours`, or nothing: the open fingers on their way in
// (from the approach waypoint, at the grasp's approach opening), or the jaws' closing span, meet
// a neighbour's surface grown by the clearance.
std::optional<std::string> neighbour_in_the_way(const Grasp& grasp, const Neighbours& neighbours, const Gripper& gripper,
                                                const PlanSettings& settings);

}  // namespace beamgrasp
