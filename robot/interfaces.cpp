#include "robot/interfaces.hpp"

// The Rig's pose arithmetic: the calibration's frames chained, so that the sequences ask for a
// camera or tool pose in the world and get the flange pose to send.
namespace beamgrasp::robot {

Pose flange_for_camera(const Calibration& cal, const Pose& world_from_camera) {
  return cal.robot_from_world * world_from_camera * rigid_inverse(cal.flange_from_camera);
}

Pose flange_for_tool(const Calibration& cal, const Pose& world_from_tool) {
  return cal.robot_from_world * world_from_tool * rigid_inverse(cal.flange_from_tool);
}

Pose Rig::flange_for_camera(const Pose& world_from_camera) const {
  return robot::flange_for_camera(calibration, world_from_camera);
}

Pose Rig::flange_for_tool(const Pose& world_from_tool) const { return robot::flange_for_tool(calibration, world_from_tool); }

Pose Rig::camera_from_world(const Pose& base_from_flange) const {
  return rigid_inverse(rigid_inverse(calibration.robot_from_world) * base_from_flange * calibration.flange_from_camera);
}

}  // namespace beamgrasp::robot
