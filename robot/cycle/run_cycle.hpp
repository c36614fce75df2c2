// The whole cycle of the paper, as a list of stage calls against the Rig: acquire (II.C, II.D,
// II.F), model (II.E, II.G), plan (III.B), pick (III.B step 12).
#pragma once

#include <optional>

#include "engine/grasp.hpp"
#include "engine/model_pipeline.hpp"
#include "robot/cycle/acquire.hpp"
#include "robot/cycle/log.hpp"
#include "robot/cycle/pick.hpp"

namespace beamgrasp::robot {

struct CycleSettings {
  AcquireSettings acquire{arm_acquisition_plan()};
  ModelSettings model;
  PlanSettings plan = [] {
    PlanSettings p;
    p.top_k = 5;  // fallbacks for the pick
    return p;
  }();
  Gripper gripper;
  PickSettings pick;
};

struct CycleResult {
  Acquisition acquisition;
  std::optional<ModelResult> model;  // set once the model is built
  PlanResult plan;
  PickResult pick;
};

// Throws MotionError (and the driver's typed errors) when the robot refuses or faults: the run
// stops there, and `out` keeps what was acquired, modelled and planned so far.
void run_cycle(Rig& rig, const CycleSettings& settings, CycleLog& log, CycleResult& out,
               const std::function<cv::Mat()>& true_mask = {});

}  // namespace beamgrasp::robot
