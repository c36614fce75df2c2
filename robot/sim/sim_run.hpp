// One whole cycle on the simulated workcell, assembled and judged: calibrate (or take a given
// calibration), add the chosen errors of a real arm, acquire, model, plan, pick, and then what the
// truth says (the geometric check on the true object, and the MuJoCo physics judge). Used
// by `beamgrasp run --robot sim` and by every run of `beamgrasp eval`.
#pragma once

#include <optional>
#include <string>

#include "engine/eval/evaluate.hpp"
#include "engine/observe/next_views.hpp"
#include "robot/cycle/run_cycle.hpp"
#include "robot/cycle/run_outcome.hpp"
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
  CarveMethod carve = CarveMethod::Lattice;    // how the views carve (engine/carve/beam_volume.hpp)
  bool silhouette_vertices = false;            // ModelSettings::silhouette_vertices
  robot::RegisterViews register_views = robot::RegisterViews::Off;  // robot/cycle/run_cycle.hpp
  bool physics = true;                         // judge the hold with the physics simulation (if built)
  bool extra_views = false;                    // --views auto (robot/cycle/run_cycle.hpp)
  int max_extra_views = 6;
  NextViewGain view_gain = NextViewGain::RimFacets;  // engine/observe/next_views.hpp
  double observed_weight = 2.0;                // the re-plan's ranking (robot/cycle/extra_views.hpp)
  double pad_seat = PlanSettings{}.pad_seat;   // PlanSettings::pad_seat (engine/grasp/grasp.hpp)
};

// The outcome of a simulated run (robot/cycle/run_outcome.hpp): the truth's fields are set.
using SimRunOutcome = robot::RunOutcome;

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
