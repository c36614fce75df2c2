#include "robot/cycle/views_plan.hpp"

#include <cmath>

#include "base/error.hpp"
#include "engine/silhouette/centering.hpp"
#include "engine/pipeline/plan_capture.hpp"
#include "robot/cycle/acquire.hpp"
#include "robot/cycle/extra_views.hpp"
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

namespace {

// A Rig for planning alone: choosing extra views asks the arm model, the calibration and the
// camera's frame period, and never moves or grabs.
class PlanningOnly : public Robot, public Camera, public LineLaser {
 public:
  explicit PlanningOnly(double frame_period_s) : period_(frame_period_s) {}
  void move(const Pose&, MotionKind, const std::string& name, double, bool) override { refuse(name); }
  void wait_until_stopped() override {}
  double close_gripper(double) override { refuse("gripper"); }
  void open_gripper(double) override { refuse("gripper"); }
  RobotState state() override { return {}; }
  Pose flange_at(double) override { return Pose::Identity(); }
  bool stop() override { return true; }
  double motion_seconds() const override { return 0; }
  Frame grab() override { refuse("camera"); }
  double frame_period_s() const override { return period_; }
  void set(bool) override {}

 private:
  [[noreturn]] static void refuse(const std::string& what) {
    throw MotionError(what, "planning only", "the acquisition plan moves nothing");
  }
  double period_;
};

// A sweep's poses: its start, then every frame (straight, the laser on), the last as its end.
void add_sweep(const Calibration& cal, const ViewCandidate& v, double speed, std::vector<PlannedPose>& out) {
  PlannedPose start;
  start.name = v.name + " start";
  start.role = "laser start";
  start.camera_from_world = v.poses.front();
  start.robot_from_flange = flange_for_camera(cal, rigid_inverse(v.poses.front()));
  start.take = TakeAt::None;
  out.push_back(start);
  for (size_t k = 0; k < v.poses.size(); ++k) {
    PlannedPose f;
    const bool last = k + 1 == v.poses.size();
    f.name = last ? v.name + " end" : v.name + " frame " + std::to_string(k);
    f.role = last ? "laser end" : "laser frame";
    f.camera_from_world = v.poses[k];
    f.robot_from_flange = flange_for_camera(cal, rigid_inverse(v.poses[k]));
    f.motion = MotionKind::Straight;
    f.speed_mm_s = speed;
    f.laser = true;
    out.push_back(f);
  }
}

}  // namespace

ViewsPlan plan_extra_views(const MotionPlanner& planner, const Calibration& cal, const Joints& home,
                           const AcquisitionPlan& plan, const ExtraViewsRequest& r) {
  const Capture& capture = *r.capture;
  const ModelResult model = build_model(capture, r.model);
  const PlanResult grasps = plan_on_model(capture, model, r.gripper, r.plan);
  PlanningOnly devices(r.frame_period_s);
  Rig rig{devices, devices, devices, planner, cal};
  ExtraViewSettings settings;
  settings.choice = r.choice;
  const double speed = plan.laser_spacing / r.frame_period_s;
  const ExtraViewChoice choice =
      choose_extra_views(rig, home, plan, capture, model, grasps, r.gripper, speed, settings);
  ViewsPlan out;
  out.centre = 0.5 * (capture.workspace.min + capture.workspace.max);
  out.workspace = capture.workspace;
  out.sweep_speed_mm_s = speed;
  out.frame_spacing_mm = plan.laser_spacing;
  for (const ViewCandidate& v : choice.chosen) {
    if (v.poses.empty()) continue;
    if (v.kind == ViewCandidate::Kind::LaserSweep) {
      add_sweep(cal, v, speed, out.poses);
      continue;
    }
    PlannedPose p;
    p.name = v.name;
    p.role = "extra view";
    p.camera_from_world = v.poses.front();
    p.robot_from_flange = flange_for_camera(cal, rigid_inverse(v.poses.front()));
    out.poses.push_back(p);
  }
  return out;
}

}  // namespace beamgrasp::robot
