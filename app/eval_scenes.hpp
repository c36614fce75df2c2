// `beamgrasp eval --scene-size N`: scenes of N objects drawn from --objects, each cleared by the
// clearing loop (robot/runs/scene_run.hpp), on every core; results.jsonl a line per scene and
// summary.md the clearance rate and the per-attempt success, with Wilson intervals, by scene size.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "robot/runs/scene_run.hpp"

namespace beamgrasp::app {

struct SceneGridRun {
  int size = 2;
  unsigned seed = 1;
  double level = 1;
  std::vector<std::string> objects;  // drawn from the pool by the seed
};

// The scenes: for each size, level and seed, `size` objects drawn from `pool` (distinct where the
// pool has enough), seeded.
std::vector<SceneGridRun> scene_grid(const std::vector<std::string>& pool, const std::vector<int>& sizes,
                                     const std::vector<unsigned>& seeds, const std::vector<double>& levels);

// One scene's line of results.jsonl.
nlohmann::json scene_record(const SceneGridRun& g, const sim::SceneRunOutcome& o);

// The line of a scene whose objects no layout fits in the disc (`why`, the layout's message): it
// is reported, with "laid_out": false, and counted apart from the scenes run, so that one draw of
// objects too large for the disc neither stops the grid nor counts as a table not cleared.
nlohmann::json unlaid_scene_record(const SceneGridRun& g, const std::string& why);

// summary.md: the command on top, then by scene size the clearance rate, the per-attempt success,
// the neighbours knocked off, the host time per object, and every scene not cleared with why (the
// scenes that could not be laid out apart, by count and draw).
std::string scene_summary_markdown(const std::vector<nlohmann::json>& records, const std::string& command);

}  // namespace beamgrasp::app
