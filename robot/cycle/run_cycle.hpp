// The whole cycle of the paper, as a list of stage calls against the Rig: acquire (II.C, II.D,
// II.F), model (II.E, II.G), plan (III.B), pick (III.B step 12).
#pragma once

#include <optional>
#include <string>

#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "robot/cycle/acquire.hpp"
#include "robot/cycle/extra_views.hpp"
#include "robot/cycle/log.hpp"
#include "robot/cycle/pick.hpp"

namespace beamgrasp::robot {

struct CycleSettings {
  AcquireSettings acquire{arm_acquisition_plan()};
  ModelSettings model = [] {
    ModelSettings m;
    // The arm's views are placed only as well as its calibration (the gate takes hand-eye errors
    // up to 1 mm and 0.2 degree) and its repeatability allow, and views that far apart carve each
    // other's rims, so the model comes out narrower than the part. A 2 px margin (0.5 mm at
    // 300 mm) absorbs that; 3 px did no better. Registering the views to each other instead
    // (register_views_in; docs/cycle.md) holds more at larger errors, but its 0 px margin breaks
    // faces up at a real arm's, so the CLI's `run` and `eval` register only views that disagree
    // (--register-views auto) and this library default leaves it off (docs/results.md,
    // "Registration").
    m.silhouettes.margin_px = 2;
    return m;
  }();
  PlanSettings plan = [] {
    PlanSettings p;
    p.top_k = 5;  // fallbacks for the pick
    return p;
  }();
  Gripper gripper;
  PickSettings pick;
  // --views auto: after the fixed plan's model and grasps, take the next-best views and sweeps
  // (robot/cycle/extra_views.hpp), then model and plan again with them.
  bool extra_views = false;
  ExtraViewSettings extra;
};

// The cycle's model registers its views as `mode` says (engine/model/model_pipeline.hpp), from the
// cycle's 2 px margin.
using beamgrasp::RegisterViews;
inline void register_views_in(CycleSettings& s, RegisterViews mode = RegisterViews::On) {
  beamgrasp::register_views_in(s.model, mode);
}

// The modelling choices a run offers (the program's modelling options, app/model_options.hpp),
// the same on the simulated workcell and on a controller.
struct ModelChoice {
  double beam_size = 2.0;                      // mm
  CarveMethod carve = kDefaultCarve;           // engine/carve/beam_volume.hpp
  bool silhouette_vertices = false;            // ModelSettings::silhouette_vertices
  bool paper = false;                          // the paper's method (use_paper_method)
  RegisterViews register_views = RegisterViews::Off;
  std::optional<int> silhouette_margin_px;     // else the cycle's 2 px
  std::optional<double> rim_tolerance_px;      // ModelSettings::rim_tolerance_px (0 on the rig)
};

// Sets the cycle's model, plan and pick for `choice`: the pick's width tolerance follows the beam.
void choose_model_in(CycleSettings& settings, const ModelChoice& choice);

// Whether and how the cycle looks again after its first plan (the program's --views auto).
struct LookAgain {
  bool enabled = false;
  int max_extra_views = 6;
  NextViewGain gain = NextViewGain::RimFacets;  // engine/observe/next_views.hpp
  double observed_weight = 2.0;                 // the re-plan's ranking (robot/cycle/extra_views.hpp)
};
void look_again_in(CycleSettings& settings, const LookAgain& look);

// The cycle's stages, in order. A robot or pipeline error stops the cycle in one of them, and the
// run reports that one (robot/runs/run_outcome.hpp), whatever the error's message says.
enum class CycleStage { Acquire, Model, Plan, Pick };

struct CycleResult {
  CycleStage stage = CycleStage::Acquire;  // the stage the cycle is in, or stopped in
  Acquisition acquisition;
  std::optional<ModelResult> model;  // set once the model is built (again after extra views)
  std::optional<ExtraViewChoice> extra_views;  // set when extra views were chosen
  PlanResult plan;
  // With extra views: the fixed plan's grasps that plan's do not repeat, which the pick tries after
  // plan's. Views registered only as well as the calibration carve each other's rims, and more
  // views carve more: at larger errors the re-plan's model can be too thin at the pads where the
  // fixed plan's grasp would have held (docs/next-views.md).
  std::vector<Grasp> fallback_grasps;
  PickResult pick;
  // What the pick tried at `rank`: plan.grasps, then fallback_grasps.
  const Grasp& grasp_at(int rank) const {
    return size_t(rank) < plan.grasps.size() ? plan.grasps[size_t(rank)]
                                             : fallback_grasps.at(size_t(rank) - plan.grasps.size());
  }
};

// The grasps of `grasps` that are not one of `already` (tips within 1 mm, axes within 3 degrees,
// the closing axis either way, widths within 1 mm): the fixed plan's fallbacks that the re-plan
// does not already try.
std::vector<Grasp> grasps_not_in(const std::vector<Grasp>& grasps, const std::vector<Grasp>& already);

// Throws MotionError (and the driver's typed errors) when the robot refuses or faults: the run
// stops there, and `out` keeps what was acquired, modelled and planned so far.
void run_cycle(Rig& rig, const CycleSettings& settings, CycleLog& log, CycleResult& out,
               const std::function<cv::Mat()>& true_mask = {});

}  // namespace beamgrasp::robot
