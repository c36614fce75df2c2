// The Robot interface over the serial driver: every move is first planned and checked with the
// arm model (joint limits, dense straight-line checks, table clearance), then sent to the
// controller; every command waits for its answer, and a failure stops the arm (the driver aborts).
#pragma once

#include <chrono>

#include "robot/interfaces.hpp"
#include "robot/motion.hpp"
#include "robot/serial/rapl.hpp"

namespace beamgrasp::robot {

class SerialRobot : public Robot {
 public:
  // speed_percent: the controller's SPEED for joint moves; straight-line speeds are turned into a
  // percentage of max_speed_mm_s (the controller's full speed).
  SerialRobot(RaplDriver& driver, const MotionPlanner& planner, double max_opening, int speed_percent = 50,
              double max_speed_mm_s = 250.0);

  void move(const Pose& base_from_flange, MotionKind kind, const std::string& name, double speed_mm_s = 0,
            bool wait = true) override;
  void wait_until_stopped() override;
  double close_gripper(double width_mm) override;
  void open_gripper(double width_mm) override;
  RobotState state() override;
  Pose flange_at(double time_s) override;  // the controller keeps no history: its pose now
  bool stop() override;  // ABORT, retried until the controller confirms it, within the deadline
  double motion_seconds() const override { return motion_seconds_; }

 private:
  double now() const;
  void account();

  RaplDriver& driver_;
  const MotionPlanner& planner_;
  double max_opening_;
  int speed_percent_;
  double max_speed_;
  Joints joints_{};
  bool joints_known_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point moving_since_{};
  bool moving_ = false;
  double motion_seconds_ = 0;
};

// The wrist laser on the controller's output line.
class SerialLaser : public LineLaser {
 public:
  explicit SerialLaser(RaplDriver& driver) : driver_(driver) {}
  void set(bool on) override { driver_.set_laser(on); }

 private:
  RaplDriver& driver_;
};

}  // namespace beamgrasp::robot
