// `beamgrasp eval`'s success.png: the pick success rate of each object and of all of them, with
// its Wilson 95% interval. One error level: a bar per object. Several: a line per object against
// the level. Objects are named by their file's stem, and the picture grows to fit its legend.
#pragma once

#include <filesystem>
#include <vector>

#include "app/eval_report.hpp"

namespace beamgrasp::app {

void write_success_plot(const std::vector<EvalRecord>& records, const std::filesystem::path& png);

}  // namespace beamgrasp::app
