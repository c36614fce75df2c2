// One whole cycle on the simulated workcell, assembled and judged: calibrate (or take a given
// calibration), add the chosen errors of a real arm, acquire, model, plan, pick, and then what the
// truth says (the geometric check on the true object, and the MuJoCo physics judge). Used
// by `beamgrasp run --robot sim` and by every run of `beamgrasp eval`.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "eval/evaluate.hpp"
#include "robot/aravis_camera.hpp"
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
  // "sim": the rendered camera as it is; "aravis:fake": the same renders served by an in-process
  // GigE Vision camera on the loopback and taken through AravisCamera (robot/sim/gige_camera.hpp).
  std::string camera = "sim";
  robot::CameraFormat camera_format;           // the Aravis camera's
};

// The outcome of a simulated run (robot/runs/run_outcome.hpp): the truth's fields are set.
using SimRunOutcome = robot::RunOutcome;

// The scene of a simulated run as run_sim_cycle builds it: the object at its seeded pose, the
// workcell with the run's errors and sensor noise, and (spec.physics) the lift felt by the physics
// judge. The reference robot bridge serves one (examples/bridge/sim_bridge.py, through python/).
class SimRunScene {
 public:
  explicit SimRunScene(const SimRunSpec& spec);
  SimRunScene(const SimRunScene&) = delete;
  SimRunScene& operator=(const SimRunScene&) = delete;

  const SimRunSpec& spec() const { return spec_; }
  const Pose& world_from_object() const { return world_from_object_; }
  SimWorkcell& cell() { return *cell_; }
  const SimWorkcell& cell() const { return *cell_; }

 private:
  SimRunSpec spec_;
  Pose world_from_object_;
  std::unique_ptr<SimWorkcell> cell_;
};

// What the truth says of the scene's last close, at the jaws' real pose: rays from the pads, and
// with spec.physics the MuJoCo judge (close with 30 N, lift, hold, shake).
struct HoldTruth {
  bool pad_rays = false;
  std::optional<bool> physics;
  std::string physics_detail;
  double judge_ms = 0;
};
HoldTruth judge_last_close(const SimRunScene& scene);

// Never throws for what a cycle can do wrong (calibration refused, motion refused, no grasp): see
// failure_stage. Throws InputError for a bad specification.
SimRunOutcome run_sim_cycle(const SimRunSpec& spec, robot::CycleLog& log);

// The simulated rig with the calibration checkerboard on the table instead of an object, its
// sensor noise seeded (the reference robot bridge serves one for `calibrate --robot bridge:...`).
std::unique_ptr<SimWorkcell> board_workcell(unsigned seed);

// Calibrates the simulated rig from the checkerboard (sensor noise seeded). Throws
// robot::CalibrationError when the gate refuses every attempt.
robot::Calibration calibrate_sim_rig(unsigned seed, robot::CycleLog& log);

// The calibration as a cycle uses it: with the run's hand-eye error on top (seeded).
robot::Calibration with_hand_eye_error(robot::Calibration used, const SimErrors& errors, unsigned seed);

// The errors of a real arm at a level: 0 none; 1 the CRS F3's (pose 0.1 mm and 0.05 degree a move,
// hand-eye 0.5 mm and 0.1 degree, laser frames 5 ms late); L, L times those.
SimErrors errors_at_level(double level);

}  // namespace beamgrasp::sim
