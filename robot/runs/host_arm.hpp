// The arm model the host checks moves with when the arm is another program's (a robot bridge, or a
// user's own script visiting `beamgrasp views`'s poses): the default rig's CRS F3-like arm
// (robot/arm/crs_f3_like.urdf) placed by the calibration's robot_from_world, with the camera, the
// laser housing and the gripper on its flange, and its rest pose.
#pragma once

#include "engine/grasp/grasp.hpp"
#include "robot/motion.hpp"
#include "robot/rig_calibration.hpp"

namespace beamgrasp::robot {

// The default rig's laser housing on the flange, where calibration starts the light's fan from
// (as `calibrate --robot sim` takes it), and what the arm model keeps off the table.
Pose default_flange_from_laser();

struct HostArm {
  HostArm(const Calibration& calibration, const Gripper& gripper);
  MotionPlanner planner;
  Joints home;  // over the table, camera down: where the plans start
};

}  // namespace beamgrasp::robot
