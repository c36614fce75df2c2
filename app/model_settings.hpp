// The modelling choices as words (the program's --beam-size, --carve, --surface, --paper,
// --register-views, --silhouette-margin, --background and --segmentation-rounds) and what they mean as the library's settings: one
// translation, shared by the command line (app/model_options.hpp) and the Python module (python/),
// so that both model and plan a capture alike.
#pragma once

#include <string>

#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "robot/cycle/run_cycle.hpp"

namespace beamgrasp::app {

struct ModelOptions {
  double beam_size = 2.0;
  bool paper = false;
  std::string carve = carve_method_name(kDefaultCarve);
  std::string surface = "auto";  // ends, silhouettes, or auto: silhouettes without laser frames, else ends
  std::string register_views = "off";
  int silhouette_margin_px = -1;  // -1: the command's own
  std::string background = "auto";  // auto, pad or colour (engine/silhouette/silhouette.hpp)
  int colour_rounds = 1;            // rounds of multi-view segmentation for the colour views
  double rim_tolerance_px = -1;     // -1: ModelSettings' own (a pixel without laser frames, else 0)
};

// "auto", "pad" or "colour" (anything else is auto: the caller checks the name).
Background background_mode(const std::string& name);

// "off", "on" or "auto" (anything else is off: the caller checks the name).
RegisterViews register_views_mode(const std::string& name);

// What the options say, as the library's settings.
ModelSettings model_settings(const ModelOptions& options);
PlanSettings plan_settings(const ModelOptions& options);  // the paper's grouping and tip with --paper
robot::ModelChoice model_choice(const ModelOptions& options);

}  // namespace beamgrasp::app
