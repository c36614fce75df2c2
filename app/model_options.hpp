// The modelling options, registered by one function on every subcommand that models (model, plan,
// loo, bench, run, eval), so that each option is spelled, checked and explained once and means the
// same everywhere. Only the default of --register-views differs: a capture's poses are taken as
// given (off), a run's views are registered where they disagree (auto).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "app/model_settings.hpp"

namespace beamgrasp::app {

// Which subcommand registers them: a run (run, eval) also offers --silhouette-margin, and
// registers its views by default where they disagree.
enum class ModelOptionsFor { Capture, Run };

// Registers --beam-size, --paper, --carve, --surface, --register-views (and, for a run,
// --silhouette-margin) on `sub`, writing into `options`.
void add_model_options(CLI::App& sub, ModelOptions& options, ModelOptionsFor kind);

// A run's looking again: --views, --max-extra-views, --view-gain, --observed-weight.
struct ViewOptions {
  std::string views = "fixed";
  int max_extra_views = 6;
  std::string view_gain = "rim";
  double observed_weight = 2.0;
};
void add_view_options(CLI::App& sub, ViewOptions& options);
robot::LookAgain look_again(const ViewOptions& options);

// The options that differ from their defaults, as they would be typed (" --carve contour ..."):
// what a report says it was made with.
std::string option_line(const ModelOptions& options, ModelOptionsFor kind);
std::string option_line(const ViewOptions& options);


}  // namespace beamgrasp::app
