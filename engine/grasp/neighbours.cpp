#include "engine/grasp/neighbours.hpp"

#include <cmath>

#include "engine/grasp/grasp.hpp"

namespace beamgrasp {

std::optional<std::string> neighbour_in_the_way(const Grasp& g, const Neighbours& neighbours, const Gripper& gripper,
                                                const PlanSettings& s) {
  if (neighbours.points.empty()) return std::nullopt;
  const double opening = opening_on_approach(g, gripper);
  // In the grasp's tool frame the approach slides everything along z by up to approach_offset, so
  // each box sweeps its own x-y extent over [z_lo - offset, z_hi]: the fingers, and the span
  // between the open jaws that closing would sweep.
  struct Swept {
    Box box;
    const char* what;
  };
  std::vector<Swept> boxes;
  for (const Box& b : finger_boxes(gripper, opening)) boxes.push_back({b, "the open fingers on their way in"});
  Box span;
  span.centre = Eigen::Vector3d(0, 0, -gripper.finger_length / 2);
  span.half = Eigen::Vector3d(gripper.jaw_width / 2, opening / 2, gripper.finger_length / 2);
  boxes.push_back({span, "the jaws' closing span"});
  const Pose tool_from_world = rigid_inverse(g.world_from_tool);
  const double back = std::abs(s.approach_offset);
  const double grow = neighbours.clearance_mm;
  for (const Eigen::Vector3d& p : neighbours.points) {
    const Eigen::Vector3d q = transform_point(tool_from_world, p);
    for (const Swept& sw : boxes) {
      const Eigen::Vector3d d = q - sw.box.centre;
      const Eigen::Vector3d h = sw.box.half + Eigen::Vector3d::Constant(grow);
      if (std::abs(d.x()) <= h.x() && std::abs(d.y()) <= h.y() && d.z() <= h.z() && d.z() >= -h.z() - back)
        return std::string(sw.what) + " meet a neighbour's model";
    }
  }
  return std::nullopt;
}

}  // namespace beamgrasp
