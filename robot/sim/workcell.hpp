// A simulated workcell assembled: the rig as built, the motion planner over the URDF arm, the
// scene, and the simulated robot, camera and laser, ready to be joined into a Rig with whatever
// calibration the run uses.
#pragma once

#include <memory>
#include <optional>

#include "robot/motion.hpp"
#include "robot/sim/devices.hpp"
#include "robot/sim/world.hpp"

namespace beamgrasp::sim {

struct WorkcellSettings {
  Gripper gripper;
  SimErrors errors;
  RenderSettings render;
  robot::MotionLimits limits;
  bool lens_distortion = true;
  unsigned build_seed = 1;         // the rig as built differs from its drawings (0: exactly as drawn)
};

class SimWorkcell {
 public:
  // The object (object coordinates) at world_from_object, or a calibration board and no object.
  SimWorkcell(const robot::ArmKinematics& arm, TriangleMesh object, const Pose& world_from_object,
              const WorkcellSettings& settings, std::optional<Checkerboard> board = {});

  robot::Rig rig(const robot::Calibration& calibration) { return {robot, camera, laser, planner, calibration}; }
  // The drawings' values: what the rig is designed to be, before calibration.
  robot::Calibration nominal_calibration() const;

  RigAsBuilt as_built;
  robot::MotionPlanner planner;
  SimWorld world;
  SimRobot robot;
  SimLaser laser;
  SimCamera camera;
};

// Joints of the arm's rest pose: over the table, camera down.
robot::Joints home_joints(const robot::ArmKinematics& arm, const Pose& robot_from_world);

// The default rig's drawings as a calibration, with a lens data sheet's intrinsics (no
// distortion, the principal point centred): what calibration starts from, before it is measured.
robot::Calibration nominal_calibration(const robot::ArmKinematics& arm);

// The arm the simulated workcell uses (the URDF's), loaded once.
const robot::ArmKinematics& default_arm();

}  // namespace beamgrasp::sim
