#include "robot/runs/host_arm.hpp"

#include "robot/sim/workcell.hpp"
#include "robot/sim/world.hpp"

namespace beamgrasp::robot {

namespace {
MotionPlanner host_planner(const Calibration& cal, const Gripper& gripper) {
  const sim::WorkcellSettings settings;
  // The laser housing's place on the flange is the drawing's: calibration finds the light plane, not the housing.
  const sim::RigAsBuilt built = sim::rig_as_built(sim::default_arm(), true, settings.build_seed);
  return MotionPlanner(sim::default_arm(), cal.robot_from_world,
                       default_flange_body(cal.flange_from_camera, built.flange_from_laser, cal.flange_from_tool,
                                           gripper.max_opening, settings.limits),
                       settings.limits);
}
}  // namespace

HostArm::HostArm(const Calibration& calibration, const Gripper& gripper)
    : planner(host_planner(calibration, gripper)), home(sim::home_joints(sim::default_arm(), calibration.robot_from_world)) {}

}  // namespace beamgrasp::robot
