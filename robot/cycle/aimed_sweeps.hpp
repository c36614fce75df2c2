// A scene's next-best laser sweep: an object some view needs but the laser stripe did not confirm
// (ambiguous: engine/scene/scene_objects.hpp) is either an object the fixed sweep did not light in
// view or a phantom where the views' cones cross. Left ambiguous, it is planned around, not on, and
// its volume blocks its neighbours' grasps until the last object standing is planned on anyway.
// One way the fixed sweep fails to light an object: the object is taller than the stripe is seen
// (engine/laser/stripe_reach.hpp), and the scene's cube, lowered to the highest laser point, also
// cut its model there (docs/scenes.md gives the scene that showed it).
//
// So a short sweep of its own is aimed at it: the plan's sweep centred over the object's
// footprint (the stripe then crosses its middle, in the middle of the camera's frame), raised
// until its stripe reaches the object's top (or, where the model reaches the lowered cube's
// ceiling, the cube's full height), tried at each heading in turn, the first the arm reaches whose
// camera and light both see the object's top unblocked by the other objects' bounds. Its frames
// join the capture's laser frames; the model is built and the scene planned again, and a real
// object is then confirmed by its points. (A phantom gets no points from it; what the new frames
// see through is left to the laser carve, as for any frame.)
#pragma once

#include <string>
#include <vector>

#include "engine/observe/next_views.hpp"
#include "engine/scene/scene_objects.hpp"
#include "robot/acquisition_plan.hpp"
#include "robot/interfaces.hpp"

namespace beamgrasp::robot {

struct AimedSweepSettings {
  bool enabled = true;
  int max_sweeps = 2;                 // ambiguous objects aimed at in one attempt, the largest first
  double margin_mm = 10.0;            // the sweep runs this far past the object's footprint each way
  // Headings about the vertical from the plan's own (engine: robot/view_candidates.hpp,
  // turned_sweep), tried in this order: the plan's, then from the other side, then across.
  std::vector<double> headings_deg{0, 180, 90, 270};
  double top_margin_mm = 10.0;        // the raised stripe reaches this far above the top it looks for
};

// How high the capture's sweep could see, and the cube the scene was carved in.
struct SweepReach {
  std::optional<double> visible_height_mm;  // sweep_visible_height of the fixed sweep
  double ceiling_mm = 0;                    // the cube's top as carved (lowered to the laser's top)
  double full_top_mm = 0;                   // the cube's top before it was lowered
};

// How much higher than the plan's the sweep over `target` runs (mm, 0 or more): enough for its
// stripe to reach top_margin_mm above the object's top, or above the full cube's top where the
// object reaches the ceiling (within a beam: its top may have been cut there). The camera and
// laser keep their angles, so the visible height rises by as much.
double aimed_sweep_raise(const SceneObject& target, const SweepReach& reach, const AimedSweepSettings& settings);

// The objects to aim at: ambiguous ones some view needs, the largest first, at most max_sweeps.
std::vector<size_t> objects_to_aim_at(const std::vector<SceneObject>& objects, const AimedSweepSettings& settings);

// The candidate sweeps over `target` (one per heading, in the settings' order, at the plan's frame
// spacing, raise_mm above its scan height), each named after the object and heading.
std::vector<ViewCandidate> aimed_sweep_candidates(const AcquisitionPlan& plan, const SceneObject& target,
                                                  const std::string& name, const AimedSweepSettings& settings,
                                                  double raise_mm = 0.0);

// Whether the segment from `from` to `to` (world) passes through any of `objects`' bounds but the
// one at index `except`; phantoms block nothing.
bool sight_blocked(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const std::vector<SceneObject>& objects,
                   size_t except);

// The sweep aimed at each object to aim at (raised by aimed_sweep_raise; where the arm reaches none
// so high, by half that, then not at all): among its candidates the arm reaches from `from`, the
// first whose middle frame's camera (and the light, where the capture gives its origin in the
// camera) sees the object's top centre clear of the other objects, else the first reached. An
// object no candidate of which the arm reaches gets none; *why says so for each.
std::vector<ViewCandidate> choose_aimed_sweeps(const Rig& rig, const Joints& from, const AcquisitionPlan& plan,
                                               const std::vector<SceneObject>& objects, const SweepReach& reach,
                                               const std::optional<Eigen::Vector3d>& light_in_camera,
                                               double sweep_speed_mm_s, const AimedSweepSettings& settings,
                                               std::vector<std::string>* why = nullptr);

}  // namespace beamgrasp::robot
