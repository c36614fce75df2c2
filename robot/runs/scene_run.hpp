// Clearing a simulated table of several unknown objects: the layout drawn from the seed
// (robot/sim/scene_layout.hpp), then attempt after attempt (robot/cycle/scene_cycle.hpp) on the
// workcell as the last one left it: the whole scene observed again, the best clear grasp picked,
// the object carried to the drop-off. The physics judge holds every object on the table, so a pick
// can push or knock a neighbour, and the next attempt sees the table as the physics left it.
// Stops when the overview finds the table empty, or after (the objects + 2) attempts.
//
// The whole set of views is taken again after each pick (not only those whose rays crossed the
// picked object): a neighbour nudged by the jaws moves out of every view's old silhouette, and a
// partial re-observation would carve it from stale ones.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "robot/cycle/scene_cycle.hpp"
#include "robot/runs/sim_run.hpp"
#include "robot/sim/scene_layout.hpp"

namespace beamgrasp::sim {

struct SceneRunSpec {
  std::vector<SimObject> objects;                  // 2 to 5 (any number the disc holds)
  unsigned seed = 1;                               // the layout, the sensor noise, the arm's errors
  SimErrors errors;
  std::optional<robot::Calibration> calibration;   // else calibrated on the simulated rig (seeded)
  Gripper gripper;
  robot::ModelChoice model;
  bool physics = true;                             // the MuJoCo judge (else the pads' rays, and the nearest object)
  SceneLayoutSettings layout;
  // Keep each attempt's capture and model in the outcome (what `run --out` writes); an eval drops
  // them once an attempt is judged: a sweep's frames are 140 MB an attempt.
  bool keep_captures = true;
};

// One attempt as the truth saw it.
struct SceneAttemptRecord {
  robot::SceneAttempt cycle;      // what the cycle saw, planned and did
  std::vector<int> on_table;      // the true objects on the table when it began (indices into SceneRunSpec::objects)
  std::vector<Pose> poses;        // and where each rested
  int true_object = -1;           // the true object (index into SceneRunSpec::objects) held, or the jaws closed on
  bool held = false;              // the cycle said held, and the truth agrees: delivered
  std::string verdict;            // "held", "dropped", "no grasp", "missed", "stopped"
  std::string reason;             // in words
  std::vector<int> knocked_off;   // true objects the attempt pushed off the table
  std::optional<double> planned_width, true_width;
  double motion_s = 0, host_ms = 0;
  double model_ms = 0;            // the model's stages (silhouettes, carve, laser, combine, mesh)
  // Host wall time of the attempt's modelling (each build_model, its laser extraction for the
  // cube's top included) and of its planning among neighbours: what a scene costs the host
  // beyond the single-object cycle's model and plan.
  double model_wall_ms = 0, plan_ms = 0;
};

struct SceneRunOutcome {
  std::vector<PlacedObject> layout;    // as laid out and settled
  std::vector<SceneAttemptRecord> attempts;
  robot::Calibration calibration;
  bool calibrated = false;
  bool cleared = false;                // every object held and delivered
  int picked = 0;                      // objects delivered
  std::vector<int> left, knocked_off;  // true objects left on the table, pushed off it
  std::string reason;                  // why the table was not cleared (empty when it was)
  std::string error;                   // a robot or pipeline error that stopped the run
  ExitStatus exit_status = ExitStatus::Ok;  // Ok cleared; Pipeline not; Robot refused or faulted
  double host_ms = 0, motion_s = 0;
};

// Throws InputError for a layout the disc cannot hold; never for what a cycle can do wrong.
SceneRunOutcome run_sim_scene(const SceneRunSpec& spec, robot::CycleLog& log);

}  // namespace beamgrasp::sim
