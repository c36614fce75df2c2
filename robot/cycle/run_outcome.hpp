// What one whole cycle leaves behind, wherever it ran: on the simulated workcell
// (robot/sim/sim_run.hpp, with what the truth says) or on a controller over a serial line
// (robot/cycle/serial_run.hpp, with whether the arm confirmed its stop). The run report
// (io/run_report.hpp) and the run folder (robot/cycle/run_folder.hpp) are made from it.
#pragma once

#include <optional>
#include <string>

#include "engine/eval/evaluate.hpp"
#include "robot/calibration.hpp"
#include "robot/cycle/run_cycle.hpp"

namespace beamgrasp::robot {

struct RunOutcome {
  CycleResult result;
  Calibration calibration;                     // as calibrated or given (before any hand-eye error)
  Pose world_from_object = Pose::Identity();
  bool calibrated = false;                     // calibrated in this run
  // The run's verdict: "held" (the cycle says held and, in simulation, the truth agrees), or the
  // stage that failed first (calibrate, acquire, model, plan, pick, truth, robot) with its reason.
  bool success = false;
  std::string failure_stage, failure_reason;
  std::string error;                           // a robot or pipeline error that stopped the cycle
  int exit_status = 0;                         // 0 held, 3 not held / no grasp / calibration, 5 robot
  std::optional<bool> stop_confirmed;          // after an error: did the robot confirm that it stopped?
  // Simulation: what the truth says about the grasp that the cycle reported held (empty without one).
  std::optional<bool> truth_geometric;         // rays from the pads: both touch, force closure
  std::optional<bool> truth_physics;           // the physics simulation: lifted, held, shaken
  std::string physics_detail;
  std::optional<ModelAccuracy> accuracy;       // of the model against the true object, where known
  bool simulated_camera = true;                // the images were rendered, so the capture has truth/
  double planned_width = 0, true_width = 0;    // of the grasp picked (true: along its closing line)
  double motion_s = 0, host_ms = 0;
  double judge_ms = 0;                         // host time of the truth checks (the physics mostly)
};

// The one wording of a stop after an error, for the log, run.json and the exit message.
inline std::string stop_words(bool confirmed) {
  return confirmed ? "stop confirmed" : "stop NOT confirmed: power the arm down";
}

}  // namespace beamgrasp::robot
