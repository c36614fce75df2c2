#include "robot/cycle/views_plan.hpp"

#include <cmath>

#include "base/error.hpp"
#include "engine/silhouette/centering.hpp"
#include "robot/cycle/acquire.hpp"
#include "robot/serial/robot_error.hpp"

namespace beamgrasp::robot {

namespace {

PlannedPose at_roll(const MotionPlanner& planner, const Calibration& cal, Joints& q, const Pose& camera_from_world,
                    const std::string& name, const std::string& role) {
  std::string why;
  const auto w = reachable_roll(planner, cal, q, camera_from_world, name, &why);
  if (!w) throw MotionError(name, "planning, nothing moved", "unreachable at every roll: " + why);
  PlannedPose p;
  p.name = name;
  p.role = role;
  p.robot_from_flange = w->base_from_flange;
  p.camera_from_world = rigid_inverse(rigid_inverse(cal.robot_from_world) * w->base_from_flange * cal.flange_from_camera);
  return p;
}

Pose camera_at(const Calibration& cal, const Pose& robot_from_flange) {
  return rigid_inverse(rigid_inverse(cal.robot_from_world) * robot_from_flange * cal.flange_from_camera);
}

}  // namespace

ViewsPlan plan_overview(const MotionPlanner& planner, const Calibration& cal, const Joints& home,
                        const AcquisitionPlan& plan) {
  Joints q = home;
  ViewsPlan out;
  out.poses.push_back(at_roll(planner, cal, q, overview_pose(plan), "overview", "overview"));
  return out;
}

ViewsPlan plan_views(const MotionPlanner& planner, const Calibration& cal, const Joints& home,
                     const AcquisitionPlan& plan, const cv::Mat& overview, double frame_period_s) {
  // Where the overview was taken: plan_overview's pose, from the same start.
  ViewsPlan out = plan_overview(planner, cal, home, plan);
  Joints q = planner.solve(out.poses[0].robot_from_flange, home).value_or(home);
  const auto est = find_object_centre(overview, cal.camera, out.poses[0].camera_from_world);
  if (!est) throw PipelineError("overview: no object edges found on the table (is the object under the camera?)");
  out.poses.clear();
  out.centre = est->centre;
  out.workspace = workspace_around(plan, est->centre);
  const std::vector<Pose> cameras = view_poses(plan, est->centre);
  for (size_t i = 0; i < cameras.size(); ++i)
    out.poses.push_back(at_roll(planner, cal, q, cameras[i], "view " + std::to_string(i), "view"));

  double lo, hi;
  sweep_span(plan, est->centre, est->min_xy.x() - plan.laser_margin, est->max_xy.x() + plan.laser_margin, lo, hi);
  out.sweep_speed_mm_s = plan.laser_spacing / frame_period_s;
  out.frame_spacing_mm = plan.laser_spacing;
  const std::vector<Waypoint6> sweep = plan_sweep(planner, cal, q, plan, est->centre, lo, hi, out.sweep_speed_mm_s, nullptr);
  PlannedPose start;
  start.name = "laser sweep start";
  start.role = "laser start";
  start.robot_from_flange = sweep[0].base_from_flange;
  start.camera_from_world = camera_at(cal, start.robot_from_flange);
  start.take = TakeAt::None;
  out.poses.push_back(start);
  // Step and shoot: frames along the straight line, each a straight move from the one before.
  const Eigen::Vector3d a = sweep[0].base_from_flange.topRightCorner<3, 1>();
  const Eigen::Vector3d b = sweep[1].base_from_flange.topRightCorner<3, 1>();
  const int frames = std::max(2, int(std::floor((b - a).norm() / plan.laser_spacing)) + 1);
  for (int k = 0; k < frames; ++k) {
    PlannedPose f;
    f.name = k + 1 == frames ? "laser sweep end" : "laser frame " + std::to_string(k);
    f.role = k + 1 == frames ? "laser end" : "laser frame";
    f.robot_from_flange = sweep[0].base_from_flange;
    f.robot_from_flange.topRightCorner<3, 1>() = a + (b - a) * (double(k) / (frames - 1));
    f.camera_from_world = camera_at(cal, f.robot_from_flange);
    f.motion = MotionKind::Straight;
    f.speed_mm_s = out.sweep_speed_mm_s;
    f.laser = true;
    out.poses.push_back(f);
  }
  return out;
}

}  // namespace beamgrasp::robot
