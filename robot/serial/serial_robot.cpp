#include "robot/serial/serial_robot.hpp"

#include <algorithm>
#include <cmath>

#include "robot/serial/pose6.hpp"

namespace beamgrasp::robot {

SerialRobot::SerialRobot(RaplDriver& driver, const MotionPlanner& planner, double max_opening, int speed_percent,
                         double max_speed_mm_s)
    : driver_(driver), planner_(planner), max_opening_(max_opening), speed_percent_(speed_percent),
      max_speed_(max_speed_mm_s) {}

double SerialRobot::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void SerialRobot::account() {
  if (!moving_) return;
  motion_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - moving_since_).count();
  moving_ = false;
}

void SerialRobot::move(const Pose& target, MotionKind kind, const std::string& name, double speed_mm_s, bool wait) {
  wait_until_stopped();
  const RobotState s = state();
  // Checked with the arm model before anything is sent: a refused move leaves the arm where it is.
  const PlannedMotion plan = planner_.plan(s.joints, target, kind, name, speed_mm_s, s.gripper_width);
  const int pct = kind == MotionKind::Straight && speed_mm_s > 0
                      ? std::clamp(int(std::lround(100.0 * speed_mm_s / max_speed_)), 1, 100)
                      : speed_percent_;
  driver_.set_speed(pct);
  if (kind == MotionKind::Straight) driver_.move_straight(pose6_of(target));
  else driver_.move(pose6_of(target));
  joints_ = plan.path.back();
  joints_known_ = true;
  moving_since_ = std::chrono::steady_clock::now();
  moving_ = true;
  if (wait) wait_until_stopped();
}

void SerialRobot::wait_until_stopped() {
  if (!moving_) return;
  driver_.wait_finished();
  account();
}

double SerialRobot::close_gripper(double width) {
  wait_until_stopped();
  if (!(width >= 0 && width <= max_opening_))
    throw MotionError("GRIP " + std::to_string(width), driver_.last_state(),
                      "width outside the gripper's range 0.." + std::to_string(max_opening_) + " mm");
  const auto t0 = std::chrono::steady_clock::now();
  driver_.grip(width);
  double w = width;
  driver_.where(&w);
  motion_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return w;
}

void SerialRobot::open_gripper(double width) {
  wait_until_stopped();
  if (!(width >= 0 && width <= max_opening_))
    throw MotionError("OPEN " + std::to_string(width), driver_.last_state(),
                      "width outside the gripper's range 0.." + std::to_string(max_opening_) + " mm");
  if (width >= max_opening_) driver_.open_gripper();
  else driver_.grip(width);
}

RobotState SerialRobot::state() {
  RobotState s;
  double grip = 0;
  s.base_from_flange = pose_of(driver_.where(&grip));
  s.gripper_width = grip;
  s.time_s = now();
  s.moving = moving_ && driver_.moving();
  if (moving_ && !s.moving) account();
  // Joints from the reported pose, on the branch the last plan chose.
  const Joints seed = joints_known_ ? joints_ : Joints{1.57, 0.3, 0.9, 0.0, 0.4, 0.0};
  if (const auto q = planner_.solve(s.base_from_flange, seed)) {
    s.joints = *q;
    if (!moving_) {
      joints_ = *q;
      joints_known_ = true;
    }
  } else {
    s.joints = seed;
  }
  return s;
}

Pose SerialRobot::flange_at(double) { return pose_of(driver_.where()); }

bool SerialRobot::stop() {
  const bool confirmed = driver_.stop_confirmed();
  account();
  return confirmed;
}

}  // namespace beamgrasp::robot
