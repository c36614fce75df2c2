// `--views auto` on the simulated rig: after the fixed plan, model what was seen, choose
// the next-best views and sweeps the arm can reach (engine/observe/next_views.hpp), and render them into
// the capture as ordinary views and laser frames, so any reader of the capture format uses them.
#pragma once

#include <string>
#include <vector>

#include "engine/model/model_pipeline.hpp"
#include "robot/cycle/extra_views.hpp"
#include "robot/sim/capture_renderer.hpp"

namespace beamgrasp::sim {

struct AutoViewSettings {
  robot::ExtraViewSettings extra;
  ModelSettings model;             // the model the choice is made on
  Gripper gripper;                 // the grasps whose surroundings weigh more
};

struct AutoViewReport {
  robot::ExtraViewChoice choice;   // motion priced from the arm's rest pose
  size_t views_added = 0, frames_added = 0;
};

// Chooses and renders the extra views into `capture` (its object at world_from_object, rendered
// as settings say). Reachability uses the default arm and the rig as drawn.
AutoViewReport add_next_best_views(SimCapture& capture, const TriangleMesh& object, const Pose& world_from_object,
                                   const SimRigSettings& settings, const AutoViewSettings& auto_settings = {});

// The choice as JSON text (what `capture --views auto` writes under truth/next_views.json).
std::string extra_view_json(const robot::ExtraViewChoice& choice);

}  // namespace beamgrasp::sim
