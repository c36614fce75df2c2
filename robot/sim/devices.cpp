#include "robot/sim/devices.hpp"

#include <algorithm>

#include <Eigen/Geometry>

#include "robot/serial/robot_error.hpp"

namespace beamgrasp::sim {

using robot::Joints;
using robot::MotionKind;

SimRobot::SimRobot(const robot::MotionPlanner& planner, const SimWorld& world, const Gripper& gripper,
                   const SimErrors& errors, const Joints& home)
    : planner_(planner), world_(world), gripper_(gripper), errors_(errors), rng_(errors.seed * 2654435761u + 17u),
      gripper_width_(gripper.max_opening),
      last_open_width_(gripper.max_opening) {
  motion_.path = {home};
  motion_.s = {0.0};
}

Joints SimRobot::joints_at(double t) const { return motion_.at(motion_.fraction_at(t - motion_start_)); }

void SimRobot::move(const Pose& target, MotionKind kind, const std::string& name, double speed_mm_s, bool wait) {
  wait_until_stopped();
  const Joints from = joints_at(now_);
  // Checked with the fingers where they stand (throws before moving).
  robot::PlannedMotion m = planner_.plan(from, target, kind, name, speed_mm_s, gripper_width_);
  if (lift_pending_) {
    // The jaws hold the object and move away with it: it comes along, or they close on.
    lift_pending_ = false;
    if (lift_judge_) {
      const std::optional<double> closing = lift_judge_(last_close_pose_);
      gripper_width_ = closing ? std::clamp(gripper_width_ - *closing, commanded_width_, gripper_.max_opening)
                               : commanded_width_;
    }
  }
  motion_ = std::move(m);
  motion_start_ = now_;
  motion_seconds_ += motion_.duration;
  previous_error_ = error_;
  error_ = errors_.pose_mm > 0 || errors_.pose_deg > 0 ? random_pose_error(rng_, errors_.pose_mm, errors_.pose_deg)
                                                        : Pose::Identity();
  ++moves_;
  if (wait) wait_until_stopped();
}

void SimRobot::wait_until_stopped() { now_ = std::max(now_, motion_start_ + motion_.duration); }

robot::RobotState SimRobot::state() {
  robot::RobotState s;
  s.joints = joints_at(now_);
  s.base_from_flange = planner_.arm().forward(s.joints);
  s.gripper_width = gripper_width_;
  s.moving = now_ < motion_start_ + motion_.duration;
  s.time_s = now_;
  return s;
}

Pose SimRobot::flange_at(double t) { return planner_.arm().forward(joints_at(t)); }

Pose SimRobot::actual_flange_at(double t) const {
  // The error grows in over the move from the last one's, as a real arm's pose error does.
  const double f = motion_.fraction_at(t - motion_start_);
  Pose e = error_;
  if (f < 1.0) {
    e = previous_error_;
    e.topRightCorner<3, 1>() += f * (error_.topRightCorner<3, 1>() - previous_error_.topRightCorner<3, 1>());
    const Eigen::Quaterniond a(Eigen::Matrix3d(previous_error_.topLeftCorner<3, 3>()));
    const Eigen::Quaterniond b(Eigen::Matrix3d(error_.topLeftCorner<3, 3>()));
    e.topLeftCorner<3, 3>() = a.slerp(f, b).toRotationMatrix();
  }
  return planner_.arm().forward(joints_at(t)) * e;
}

Pose SimRobot::actual_world_from_tool() const {
  return rigid_inverse(world_.rig().robot_from_world) * actual_flange_at(now_) * world_.rig().flange_from_tool;
}

double SimRobot::close_gripper(double width) {
  wait_until_stopped();
  if (!(width >= 0 && width <= gripper_.max_opening))
    throw robot::MotionError("GRIP " + std::to_string(width), "gripper at " + std::to_string(gripper_width_) + " mm",
                             "width outside the gripper's range 0.." + std::to_string(gripper_.max_opening) + " mm");
  last_close_pose_ = actual_world_from_tool();
  const double open_before = gripper_width_;  // the jaws close from where they stand
  last_open_width_ = open_before;
  last_closing_ = world_.has_object() ? world_.close_jaws(last_close_pose_, gripper_, gripper_width_, width)
                                      : JawClosing{width, {false, false}, 0};
  gripper_width_ = last_closing_.width;
  commanded_width_ = width;
  lift_pending_ = world_.has_object() && gripper_width_ > width + 1e-9;  // stopped on something
  last_hold_ = {};
  if (world_.has_object()) {
    Grasp g;
    g.world_from_tool = actual_world_from_tool();
    g.width = gripper_width_;
    g.approach_opening = open_before;
    last_hold_ = check_grasp_on_truth(g, gripper_, world_.object_in_world(), 0.5);
  }
  now_ += kGripperSeconds;
  motion_seconds_ += kGripperSeconds;
  return gripper_width_;
}

void SimRobot::open_gripper(double width) {
  wait_until_stopped();
  if (!(width >= 0 && width <= gripper_.max_opening))
    throw robot::MotionError("OPEN " + std::to_string(width), "gripper at " + std::to_string(gripper_width_) + " mm",
                             "width outside the gripper's range 0.." + std::to_string(gripper_.max_opening) + " mm");
  gripper_width_ = width;
  last_closing_ = {};
  lift_pending_ = false;
  now_ += kGripperSeconds;
  motion_seconds_ += kGripperSeconds;
}

bool SimRobot::stop() {
  // Freeze where the arm is now.
  const Joints q = joints_at(now_);
  motion_ = {};
  motion_.path = {q};
  motion_.s = {0.0};
  motion_start_ = now_;
  return true;
}

CameraMount mount_on(SimRobot& robot) {
  return {[&robot](double t) { return robot.actual_flange_at(t); }, [&robot] { return robot.now(); },
          [&robot](double dt) { robot.advance(dt); }};
}

SimCamera::SimCamera(const SimWorld& world, CameraMount mount, const SimLaser& laser, RenderSettings render,
                     double laser_timing_ms)
    : world_(world), mount_(std::move(mount)), laser_(laser), render_(render), timing_s_(laser_timing_ms / 1000.0) {}

robot::Frame SimCamera::grab() {
  const double mid = mount_.now() + frame_period_s() / 2;
  const RigAsBuilt& rig = world_.rig();
  const double exposed_at = laser_.on() ? mid + timing_s_ : mid;
  const Pose world_from_camera =
      rigid_inverse(rig.robot_from_world) * mount_.actual_base_from_flange(exposed_at) * rig.flange_from_camera;
  const Pose camera_from_world = rigid_inverse(world_from_camera);
  RenderSettings r = render_;
  r.seed = render_.seed * 7919u + unsigned(frames_);
  robot::Frame f;
  f.time_s = mid;
  if (laser_.on()) {
    LaserSettings ls{rig.laser_plane_in_camera, rig.laser_origin_in_camera};
    r.noise_sigma = 0;
    r.supersample = 1;  // the dimmed background needs no anti-aliasing; the stripe is one ray a pixel anyway
    f.image = world_.scene().render_laser(rig.camera, camera_from_world, ls, r);
  } else {
    f.image = world_.scene().render_gray(rig.camera, camera_from_world, r);
    last_mask_ = world_.scene().render_mask(rig.camera, camera_from_world);
  }
  ++frames_;
  mount_.expose(frame_period_s());
  return f;
}

}  // namespace beamgrasp::sim
