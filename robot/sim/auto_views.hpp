// `--views auto` on the simulated rig (issue 14): after the fixed plan, model what was seen, choose
// the next-best views and sweeps the arm can reach (engine/next_views.hpp), and render them into
// the capture as ordinary views and laser frames, so any reader of the capture format uses them.
#pragma once

#include <string>
#include <vector>

#include "engine/model_pipeline.hpp"
#include "engine/next_views.hpp"
#include "robot/sim/rig.hpp"
#include "robot/view_candidates.hpp"

namespace beamgrasp::sim {

struct AutoViewSettings {
  NextViewSettings choice;
  robot::CandidateSpace space;
  ModelSettings model;             // the model the choice is made on
  Gripper gripper;                 // the grasps whose surroundings weigh more
  int weighted_grasps = 3;         // the best this many grasps' contacts
};

struct AutoViewReport {
  NextViewPlan plan;
  std::vector<ViewCandidate> reachable;  // as reached (the view's roll, the sweep's direction);
                                        // plan's indices are into these
  std::vector<ViewCandidate> chosen;   // the plan's choice in the order the arm takes them
  size_t candidates = 0;
  double motion_s = 0;             // the arm's time to take them in order from its rest pose
  size_t views_added = 0, frames_added = 0;
};

// Chooses and renders the extra views into `capture` (its object at world_from_object, rendered
// as settings say). Reachability uses the default arm and the rig as drawn.
AutoViewReport add_next_best_views(SimCapture& capture, const TriangleMesh& object, const Pose& world_from_object,
                                   const SimRigSettings& settings, const AutoViewSettings& auto_settings = {});

// The report as JSON text (what `capture --views auto` writes under truth/next_views.json).
std::string auto_view_report_json(const AutoViewReport& report);

}  // namespace beamgrasp::sim
