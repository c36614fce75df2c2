// What `beamgrasp run --objects A,B,... --out DIR` keeps: run.json (format "scene-run/1": the
// layout, every attempt with the objects modelled and their evidence, the grasp, held or not and
// why, and whether the table was cleared), and for each attempt attempts/NN/: its capture (with
// truth/: the union and each object under truth/objects/), model.ply and the objects it was
// separated into (objects/KK.ply, in the order run.json lists them).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "robot/cycle/log.hpp"
#include "robot/runs/scene_run.hpp"

namespace beamgrasp::robot {

struct SceneRunRequest {
  std::string robot = "sim";
  std::vector<std::string> objects;  // as named on the command line
  unsigned seed = 1;
  sim::SimErrors errors;
  std::string calibration_file;      // empty: calibrated in the run
};

nlohmann::json scene_run_json(const SceneRunRequest& request, const sim::SceneRunOutcome& outcome, const CycleLog& log);

// Writes everything into `folder` (an io::OutputFolder's path: it lands as a whole on commit).
void write_scene_run_folder(const std::filesystem::path& folder, const SceneRunRequest& request,
                            const sim::SceneRunOutcome& outcome, const CycleLog& log);

}  // namespace beamgrasp::robot
