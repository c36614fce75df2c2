// One whole cycle on the simulated workcell, assembled and judged: calibrate (or take a given
// calibration), add the chosen errors of a real arm, acquire, model, plan, pick, and then what the
// truth says (the geometric check on the true object, and the physics judge when built in). Used
// by `beamgrasp run --robot sim` and by every run of `beamgrasp eval`.
#pragma once

#include <optional>
#include <string>

#include "engine/evaluate.hpp"
#include "robot/cycle/run_cycle.hpp"
#include "robot/sim/object_set.hpp"
#include "robot/sim/objects.hpp"
#include "robot/sim/workcell.hpp"

namespace beamgrasp::sim {

struct SimRunSpec {
  SimObject object;                            // its mesh (object mm) and convex parts
  PoseKind pose = PoseKind::Flat;
  unsigned seed = 1;                           // pose, sensor noise, the arm's errors
  SimErrors errors;                            // errors.seed is set from seed
  std::optional<robot::Calibration> calibration;  // else calibrated on the simulated rig (seeded)
  Gripper gripper;
  double beam_size = 2.0;
  std::optional<int> silhouette_margin_px;     // else the cycle's default
  CarveMethod carve = CarveMethod::Lattice;    // how the views carve (engine/beam_volume.hpp)
  bool physics = true;                         // judge the hold with the physics simulation (if built)
};

struct SimRunOutcome {
  robot::CycleResult result;
  robot::Calibration calibration;              // as calibrated or given (before the hand-eye error)
  Pose world_from_object = Pose::Identity();
  bool calibrated = false;                     // calibrated in this run
  // The run's verdict: "held" (the cycle says held and the truth agrees), or the stage that failed
  // first (calibrate, acquire, model, plan, pick, truth) with its reason.
  bool success = false;
  std::string failure_stage, failure_reason;
  std::string error;                           // a robot or pipeline error that stopped the cycle
  int exit_status = 0;                         // 0 held, 3 not held / no grasp / calibration, 5 robot
  // What the truth says about the grasp that the cycle reported held (empty without one).
  std::optional<bool> truth_geometric;         // rays from the pads: both touch, force closure
  std::optional<bool> truth_physics;           // the physics simulation: lifted, held, shaken
  std::string physics_detail;
  std::optional<ModelAccuracy> accuracy;
  double planned_width = 0, true_width = 0;    // of the grasp picked (true: along its closing line)
  double motion_s = 0, host_ms = 0;
  double judge_ms = 0;                         // host time of the truth checks (the physics mostly)
};

// Never throws for what a cycle can do wrong (calibration refused, motion refused, no grasp): see
// failure_stage. Throws InputError for a bad specification.
SimRunOutcome run_sim_cycle(const SimRunSpec& spec, robot::CycleLog& log);

// Calibrates the simulated rig from the checkerboard (sensor noise seeded). Throws
// robot::CalibrationError when the gate refuses every attempt.
robot::Calibration calibrate_sim_rig(unsigned seed, robot::CycleLog& log);

// The arm the simulated workcell uses (the URDF's), loaded once.
const robot::ArmKinematics& default_arm();

// The errors of a real arm at a level: 0 none; 1 the CRS F3's (pose 0.1 mm and 0.05 degree a move,
// hand-eye 0.5 mm and 0.1 degree, laser frames 5 ms late); L, L times those.
SimErrors errors_at_level(double level);

}  // namespace beamgrasp::sim
