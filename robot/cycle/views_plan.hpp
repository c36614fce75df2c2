// The acquisition as a list of poses for any arm to visit (`beamgrasp views`): the same overview,
// views and laser sweep that acquire() flies (robot/cycle/acquire.hpp), each checked with the host's
// arm model at the roll the cycle would take, in the order to visit them. Two steps, because the
// views depend on where the object is: first the overview alone; then, from the overview image,
// the nine views around the object's centre and the sweep over its extent.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/observe/next_views.hpp"
#include "robot/acquisition_plan.hpp"
#include "robot/motion.hpp"

namespace beamgrasp::robot {

// What to do at a pose.
enum class TakeAt { Image, None };

struct PlannedPose {
  std::string name;            // "overview", "view 3", "laser sweep start", "laser frame 12", "laser sweep end"
  std::string role;            // "overview", "view", "extra view", "laser start", "laser frame", "laser end"
  Pose camera_from_world;      // where the camera is to be (the capture's camera_from_world)
  Pose robot_from_flange;      // the flange pose that puts it there
  MotionKind motion = MotionKind::Joint;  // how to come to it from the pose before
  double speed_mm_s = 0;       // straight moves: the tool's speed (the sweep's)
  bool laser = false;          // the laser on while there
  TakeAt take = TakeAt::Image;
};

struct ViewsPlan {
  std::vector<PlannedPose> poses;  // in the order to visit them
  std::optional<Eigen::Vector3d> centre;  // world, the object's centre the overview found
  std::optional<Workspace> workspace;     // the beam volume around it (the capture's workspace)
  double sweep_speed_mm_s = 0;  // a continuous sweep: from "laser sweep start" to "laser sweep end"
  double frame_spacing_mm = 0;  // step-and-shoot: the "laser frame" poses, this far apart
};

// The overview: the camera straight down over the table's origin, at the first roll the arm model
// reaches from `home`. Throws MotionError when none does.
ViewsPlan plan_overview(const MotionPlanner& planner, const Calibration& cal, const Joints& home,
                        const AcquisitionPlan& plan);

// From the overview image taken at plan_overview's pose: the object's centre and extent (II.C),
// the nine views at the rolls the arm model reaches, and the laser sweep (both its ends and its
// step-and-shoot frames, frame_period_s apart at the continuous speed). Throws PipelineError
// when the overview shows no object, MotionError when a pose cannot be reached.
ViewsPlan plan_views(const MotionPlanner& planner, const Calibration& cal, const Joints& home,
                     const AcquisitionPlan& plan, const cv::Mat& overview, double frame_period_s);

// After a capture: the next-best views and laser sweeps (engine/observe/next_views.hpp, as
// `run --views auto` chooses them) for the model and grasps planned from it, the arm model
// reaching each from `home`: views as "extra view", sweeps as their start, frames and end, in the
// order to visit them. Empty when nothing is worth another look. Throws what modelling and
// planning throw (PipelineError for a capture that carves to nothing).
struct ExtraViewsRequest {
  const Capture* capture = nullptr;
  ModelSettings model;
  PlanSettings plan;
  Gripper gripper;
  NextViewSettings choice;
  double frame_period_s = 1.0 / 30.0;
};
ViewsPlan plan_extra_views(const MotionPlanner& planner, const Calibration& cal, const Joints& home,
                           const AcquisitionPlan& plan, const ExtraViewsRequest& request);

}  // namespace beamgrasp::robot
