// Planning among neighbours: grasps planned on one object of a scene (engine/scene/scene_objects.hpp)
// with the fingers, on their way in and closed, clear of every other object's model (grown by its
// width uncertainty) and of every ambiguous volume (a phantom, which no view needs, is none); then
// the order to pick the objects in.
#pragma once

#include <string>
#include <vector>

#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/scene/scene_objects.hpp"

namespace beamgrasp {

struct ScenePlanSettings {
  SceneObjectSettings objects;
  // The neighbours' models grown by this all round: a hull can be narrower than its object by
  // the views' misregistration (a few px, 1-3 mm at the scene's range).
  double neighbour_clearance_mm = 3.0;
  // Test which views need each object, and take one the laser did not confirm that no view needs
  // for a phantom (engine/scene/view_support.hpp): no neighbour to plan around.
  bool test_views = true;
  ViewSupportSettings support;
};

struct ObjectPlan {
  int object = -1;                 // index into ScenePlan::objects
  PlanResult plan;                 // planned on the object's mesh among its neighbours (engine/grasp/neighbours.hpp)
  int blocked_by_neighbours = 0;   // candidates that passed every other check but met a neighbour
  double score = 0;                // its place in the pick order (higher first)
  std::string reason;              // in words: why it stands where it does in the order
};

struct ScenePlan {
  std::vector<SceneObject> objects;
  std::vector<ObjectPlan> plans;   // one per object, in pick order (ambiguous ones last, with no grasps)
  // Every clear grasp, best object first and each object's best first: what the pick tries in turn.
  std::vector<Grasp> ranked;
  std::vector<int> ranked_object;  // the object of each ranked grasp
  std::string reason;              // why nothing can be picked (empty when something can)
};

// Plans on each confirmed object of the model, against its neighbours. The order: objects with a
// clear grasp first, by the quality of their best one (the planner's own ranking: common area,
// observed surface, the lever of the weight) times how far they stand from their nearest
// neighbour (room for the fingers; 20 mm and more count fully). Isolated, tall and well-observed
// objects tend to win, as they should: they are the surest picks.
ScenePlan plan_scene(const ModelResult& model, const Gripper& gripper, const PlanSettings& settings,
                     const ScenePlanSettings& scene = {});

}  // namespace beamgrasp
