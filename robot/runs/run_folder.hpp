// What `beamgrasp run --out DIR` keeps: run.json (io/run_report.hpp) made from the run's outcome
// and log, the capture it acquired (with truth/ when the camera was rendered), grasp.json and
// model.ply when a model was built, and calibration.json when the run calibrated.
#pragma once

#include <filesystem>
#include <string>

#include "io/run_report.hpp"
#include "robot/cycle/log.hpp"
#include "robot/runs/run_outcome.hpp"
#include "robot/sim/world.hpp"

namespace beamgrasp::robot {

// What was asked of the run, as the report states it.
struct RunRequest {
  std::string robot, object, pose;
  unsigned seed = 1;
  sim::SimErrors errors;
  std::string calibration_file;  // empty: calibrated in the run
};

io::RunReport run_report(const RunRequest& request, const RunOutcome& outcome, const CycleLog& log);

// Writes everything into `folder` (an io::OutputFolder's path: it lands as a whole on commit).
// `object_mesh` (object coordinates) is the truth a rendered capture carries.
void write_run_folder(const std::filesystem::path& folder, const io::RunReport& report, RunOutcome& outcome,
                      const TriangleMesh& object_mesh, const Gripper& gripper);

}  // namespace beamgrasp::robot
