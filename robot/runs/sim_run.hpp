// One whole cycle on the simulated workcell, assembled and judged: calibrate (or take a given
// calibration), add the chosen errors of a real arm, acquire, model, plan, pick, and then what the
// truth says (the geometric check on the true object, and the MuJoCo physics judge). Used
// by `beamgrasp run --robot sim` and by every run of `beamgrasp eval`.
#pragma once

#include <optional>
#include <string>

#include "eval/evaluate.hpp"
#include "engine/observe/next_views.hpp"
#include "robot/cycle/run_cycle.hpp"
#include "robot/runs/run_outcome.hpp"
#include "robot/sim/object_set.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/workcell.hpp"

namespace beamgrasp::sim {

struct SimRunSpec {
  SimObject object;                            // its mesh (object mm) and convex parts
  PoseKind pose = PoseKind::Flat;
  unsigned seed = 1;                           // pose, sensor noise, the arm's errors
  SimErrors errors;                            // errors.seed is set from seed
  std::optional<robot::Calibration> calibration;  // else calibrated on the simulated rig (seeded)
  Gripper gripper;
  robot::ModelChoice model;                    // robot/cycle/run_cycle.hpp
  bool physics = true;                         // judge the hold with the physics simulation (MuJoCo)
  robot::LookAgain look;                       // robot/cycle/run_cycle.hpp
  double pad_seat = PlanSettings{}.pad_seat;   // PlanSettings::pad_seat (engine/grasp/grasp.hpp)
};

// The outcome of a simulated run (robot/runs/run_outcome.hpp): the truth's fields are set.
using SimRunOutcome = robot::RunOutcome;

// Never throws for what a cycle can do wrong (calibration refused, motion refused, no grasp): see
// failure_stage. Throws InputError for a bad specification.
SimRunOutcome run_sim_cycle(const SimRunSpec& spec, robot::CycleLog& log);

// Calibrates the simulated rig from the checkerboard (sensor noise seeded). Throws
// robot::CalibrationError when the gate refuses every attempt.
robot::Calibration calibrate_sim_rig(unsigned seed, robot::CycleLog& log);

// The errors of a real arm at a level: 0 none; 1 the CRS F3's (pose 0.1 mm and 0.05 degree a move,
// hand-eye 0.5 mm and 0.1 degree, laser frames 5 ms late); L, L times those.
SimErrors errors_at_level(double level);

}  // namespace beamgrasp::sim
