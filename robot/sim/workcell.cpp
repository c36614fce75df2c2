#include "robot/sim/workcell.hpp"

#include "base/error.hpp"
#include "robot/acquisition_plan.hpp"

namespace beamgrasp::sim {

robot::Joints home_joints(const robot::ArmKinematics& arm, const Pose& robot_from_world) {
  // Flange 500 mm over the world origin, pointing down, found from a seed facing the table.
  const Pose world_from_flange = look_at(Eigen::Vector3d(0, 0, 520), Eigen::Vector3d::Zero()).inverse();
  const auto q = arm.inverse(robot_from_world * world_from_flange, robot::Joints{1.57, 0.3, 0.9, 0.0, 0.4, 0.0});
  if (!q) throw PipelineError("the arm cannot reach its rest pose over the table");
  return *q;
}

SimWorkcell::SimWorkcell(const robot::ArmKinematics& arm, TriangleMesh object, const Pose& world_from_object,
                         const WorkcellSettings& s, std::optional<Checkerboard> board)
    : as_built(rig_as_built(arm, s.lens_distortion, s.build_seed)),
      planner(arm, as_built.robot_from_world,
              robot::default_flange_body(as_built.flange_from_camera, as_built.flange_from_laser, as_built.flange_from_tool,
                                         s.gripper.max_opening, s.limits),
              s.limits),
      world(as_built, std::move(object), world_from_object, board),
      robot(planner, world, s.gripper, s.errors, home_joints(arm, as_built.robot_from_world)),
      camera(world, mount_on(robot), laser, s.render, s.errors.laser_timing_ms) {}

robot::Calibration SimWorkcell::nominal_calibration() const { return sim::nominal_calibration(planner.arm()); }

robot::Calibration nominal_calibration(const robot::ArmKinematics& arm) {
  robot::Calibration c = rig_as_built(arm, false, 0).as_calibration();  // the drawings
  // Nominal intrinsics from the lens's data sheet: no distortion, the principal point centred.
  c.camera.dist = {};
  c.camera.K(0, 0) = c.camera.K(1, 1) = 1100.0;
  return c;
}

const robot::ArmKinematics& default_arm() {
  static const robot::ArmKinematics arm(robot::default_arm_urdf(), "base", "flange");
  return arm;
}

}  // namespace beamgrasp::sim
