// What one whole cycle leaves behind, wherever it ran: on the simulated workcell
// (robot/runs/sim_run.hpp, with what the truth says) or on a controller over a serial line
// (robot/runs/serial_run.hpp, with whether the arm confirmed its stop). The run report
// (io/run_report.hpp) and the run folder (robot/runs/run_folder.hpp) are made from it.
#pragma once

#include <optional>
#include <string>

#include "base/error.hpp"
#include "eval/evaluate.hpp"
#include "robot/rig_calibration.hpp"
#include "robot/cycle/run_cycle.hpp"

namespace beamgrasp::robot {

// Where a run stopped short of a held pick: calibration, a stage of the cycle, or the truth (the
// cycle said held, the simulation's truth did not agree).
enum class RunStage { None, Calibrate, Acquire, Model, Plan, Pick, Truth };

// The stage's name in run.json and results.jsonl ("" for None).
const char* run_stage_name(RunStage stage);
RunStage run_stage_of(CycleStage stage);

struct RunOutcome {
  CycleResult result;
  Calibration calibration;                     // as calibrated or given (before any hand-eye error)
  Pose world_from_object = Pose::Identity();
  bool calibrated = false;                     // calibrated in this run
  // The run's verdict: held (the cycle says held and, in simulation, the truth agrees), or the
  // stage that failed first with its reason (for people; code branches on the stage and status).
  bool success = false;
  RunStage failure_stage = RunStage::None;
  std::string failure_reason;
  std::string error;                           // a robot or pipeline error that stopped the cycle
  ExitStatus exit_status = ExitStatus::Ok;     // Ok held; Pipeline not held, no grasp, calibration; Robot
  // Marks the run failed at `stage`, with the reason and the exit status it gives.
  void fail(RunStage stage, std::string reason, ExitStatus status) {
    failure_stage = stage;
    failure_reason = std::move(reason);
    exit_status = status;
  }
  // A robot or pipeline error stopped the cycle in `stage`: kept as the error, and the failure.
  void stopped(RunStage stage, const std::string& what, ExitStatus status) {
    error = what;
    fail(stage, what, status);
  }
  std::optional<bool> stop_confirmed;          // after an error: did the robot confirm that it stopped?
  // Simulation: what the truth says about the grasp that the cycle reported held (empty without one).
  std::optional<bool> truth_geometric;         // rays from the pads: both touch, force closure
  std::optional<bool> truth_physics;           // the physics simulation: lifted, held, shaken
  std::string physics_detail;
  std::optional<ModelAccuracy> accuracy;       // of the model against the true object, where known
  bool simulated_camera = true;                // the images were rendered, so the capture has truth/
  double planned_width = 0, true_width = 0;    // of the grasp picked (true: along its closing line)
  // Simulation: the last grasp the jaws closed on, held or not: the stops the pick accepted and the
  // part's true width along its closing line (does the stated interval hold the truth?).
  struct WidthCheck {
    double planned = 0, low = 0, high = 0, true_width = 0;
    double lowest_finger_mm = 0;  // the open fingers' lowest corner above the true table when they closed
  };
  std::optional<WidthCheck> width_check;
  double motion_s = 0, host_ms = 0;
  double judge_ms = 0;                         // host time of the truth checks (the physics mostly)
};

// The one wording of a stop after an error, for the log, run.json and the exit message.
inline std::string stop_words(bool confirmed) {
  return confirmed ? "stop confirmed" : "stop NOT confirmed: power the arm down";
}

}  // namespace beamgrasp::robot
