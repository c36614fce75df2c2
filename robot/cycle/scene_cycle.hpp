// One pick from a table of several unknown objects, written once against the Rig interfaces: the
// overview, the views and the laser sweep over the whole scene (the beam volume widened to hold
// it: robot/acquisition_plan.hpp, widened_for_scene), the model separated into objects, grasps
// planned on each clear of the others (engine/scene/plan_scene.hpp), a sweep aimed at each object
// the laser did not confirm and the scene planned again (robot/cycle/aimed_sweeps.hpp), the pick
// of the best, and the object carried to the drop-off. The clearing loop (robot/runs/scene_run.hpp) calls it until the
// overview finds the table empty.
#pragma once

#include <functional>

#include "engine/scene/plan_scene.hpp"
#include "robot/cycle/aimed_sweeps.hpp"
#include "robot/cycle/run_cycle.hpp"

namespace beamgrasp::robot {

struct SceneCycleSettings {
  CycleSettings cycle;          // its acquisition plan widened for the scene's disc
  ScenePlanSettings scene;
  AimedSweepSettings aimed;     // a sweep aimed at each object the laser did not confirm
  double disc_mm = 160.0;       // the objects lie within a disc this wide about disc_centre
  Eigen::Vector2d disc_centre{25.0, 0.0};
  // Where a held object is carried and let go: the tool pointing down this high over a point
  // beside the disc (world mm), clear of the table's objects.
  Eigen::Vector3d drop_off{25.0, 130.0, 150.0};
};

// The single-object cycle's settings with the acquisition widened for the disc. The default disc
// stands 60 mm further from the arm's base than the paper's object: nearer the base the F3-like
// arm cannot point its tool straight down (x < -30 mm at the approach's height; `run --objects`
// lays its scenes out there for that reason).
SceneCycleSettings scene_cycle_settings(const CycleSettings& cycle, double disc_mm = 160.0,
                                        const Eigen::Vector2d& disc_centre = Eigen::Vector2d(25.0, 0.0));

struct SceneAttempt {
  CycleResult cycle;            // the acquisition, the model, the pick (cycle.plan.grasps: scene.ranked)
  ScenePlan scene;              // the objects found and their plans
  bool table_empty = false;     // the overview found no object: the table is clear
  int picked_object = -1;       // the scene object whose grasp held (index into scene.objects)
  bool delivered = false;       // carried to the drop-off and let go
  // Objects the laser did not confirm that some view needs, after the fixed sweep; the sweeps
  // aimed at them (robot/cycle/aimed_sweeps.hpp), after which `scene` was planned again.
  int ambiguous_before_aim = 0;
  std::vector<std::string> aimed_sweeps;
};

// Throws MotionError (and the driver's typed errors) when the robot refuses or faults, and
// PipelineError when a stage cannot go on; `out` keeps what was done so far.
void run_scene_attempt(Rig& rig, const SceneCycleSettings& settings, CycleLog& log, SceneAttempt& out,
                       const std::function<cv::Mat()>& true_mask = {});

}  // namespace beamgrasp::robot
