// The beamgrasp program's subcommands. Each registers its options on the CLI11 app and, when chosen,
// runs and returns its exit status (beamgrasp::ExitStatus, base/error.hpp, numbered there only).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

#include "base/error.hpp"

namespace beamgrasp::app {


// Registers `capture`; the returned function runs it.
std::function<ExitStatus()> add_capture_command(CLI::App& app);
// Registers `model`.
std::function<ExitStatus()> add_model_command(CLI::App& app);
// Registers `plan`.
std::function<ExitStatus()> add_plan_command(CLI::App& app);
// Registers `run`.
std::function<ExitStatus()> add_run_command(CLI::App& app);
// Registers `calibrate`.
std::function<ExitStatus()> add_calibrate_command(CLI::App& app);
// Registers `eval`.
std::function<ExitStatus()> add_eval_command(CLI::App& app);
// Registers `import`.
std::function<ExitStatus()> add_import_command(CLI::App& app);
// Registers `loo`.
std::function<ExitStatus()> add_loo_command(CLI::App& app);
// Registers `views`.
std::function<ExitStatus()> add_views_command(CLI::App& app);
// Registers `bench`.
std::function<ExitStatus()> add_bench_command(CLI::App& app);

}  // namespace beamgrasp::app
