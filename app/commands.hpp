// The beamgrasp program's subcommands. Each registers its options on the CLI11 app and runs when
// chosen. Exit statuses (documented in --help): 0 success, 1 bad input (a file, key or value),
// 2 bad usage, 3 the pipeline could not go on (nothing to grasp, model carved away, the pick did not
// hold), 4 internal, 5 the robot refused a motion or faulted (it was stopped).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

#include "kernels/error.hpp"

namespace beamgrasp::app {

// The values of beamgrasp::ExitStatus (kernels/error.hpp), as the ints a command returns.
enum ExitCode { kOk = 0, kBadInput = 1, kUsage = 2, kPipeline = 3, kInternal = 4, kRobot = 5 };
static_assert(int(ExitStatus::Robot) == kRobot && int(ExitStatus::BadInput) == kBadInput);

// Registers `capture`; the returned function runs it.
std::function<int()> add_capture_command(CLI::App& app);
// Registers `model`.
std::function<int()> add_model_command(CLI::App& app);
// Registers `plan`.
std::function<int()> add_plan_command(CLI::App& app);
// Registers `run`.
std::function<int()> add_run_command(CLI::App& app);
// Registers `calibrate`.
std::function<int()> add_calibrate_command(CLI::App& app);
// Registers `eval`.
std::function<int()> add_eval_command(CLI::App& app);
// Registers `import`.
std::function<int()> add_import_command(CLI::App& app);
// Registers `loo`.
std::function<int()> add_loo_command(CLI::App& app);
// Registers `bench`.
std::function<int()> add_bench_command(CLI::App& app);

}  // namespace beamgrasp::app
