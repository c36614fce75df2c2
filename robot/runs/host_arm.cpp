#include "robot/runs/host_arm.hpp"

#include "robot/sim/workcell.hpp"
#include "robot/sim/world.hpp"

namespace beamgrasp::robot {

Pose default_flange_from_laser() {
  return sim::rig_as_built(sim::default_arm(), true, sim::WorkcellSettings{}.build_seed).flange_from_laser;
}

namespace {
MotionPlanner host_planner(const Calibration& cal, const Gripper& gripper) {
  const sim::WorkcellSettings settings;
  return MotionPlanner(sim::default_arm(), cal.robot_from_world,
                       default_flange_body(cal.flange_from_camera, default_flange_from_laser(), cal.flange_from_tool,
                                           gripper.max_opening, settings.limits),
                       settings.limits);
}
}  // namespace

HostArm::HostArm(const Calibration& calibration, const Gripper& gripper)
    : planner(host_planner(calibration, gripper)), home(sim::home_joints(sim::default_arm(), calibration.robot_from_world)) {}

}  // namespace beamgrasp::robot
