// The simulated robot, camera and laser: the Rig interfaces over the SimWorld. Time is simulated:
// the robot's clock advances by each motion's planned duration and by each camera exposure, so a
// cycle reports how long it would take on the arm.
#pragma once

#include <functional>
#include <optional>
#include <random>

#include "eval/grasp_eval.hpp"

#include "robot/interfaces.hpp"
#include "robot/motion.hpp"
#include "robot/sim/world.hpp"

namespace beamgrasp::sim {

class SimRobot : public robot::Robot {
 public:
  SimRobot(const robot::MotionPlanner& planner, const SimWorld& world, const Gripper& gripper, const SimErrors& errors,
           const robot::Joints& home);

  void move(const Pose& base_from_flange, robot::MotionKind kind, const std::string& name, double speed_mm_s = 0,
            bool wait = true) override;
  void wait_until_stopped() override;
  double close_gripper(double width_mm) override;
  void open_gripper(double width_mm) override;
  robot::RobotState state() override;
  Pose flange_at(double time_s) override;
  bool stop() override;
  double motion_seconds() const override { return motion_seconds_; }

  // Simulation only: where the flange really is at time_s (the reported pose with the move's error).
  Pose actual_flange_at(double time_s) const;
  void advance(double seconds) { now_ += seconds; }
  double now() const { return now_; }
  const JawClosing& last_closing() const { return last_closing_; }
  // The last close judged on the true object at the jaws' real pose (both touch, force closure).
  const GraspTruthCheck& last_hold() const { return last_hold_; }
  // Where the jaws really were (tool frame, world) when they last closed.
  const Pose& last_close_world_from_tool() const { return last_close_pose_; }
  // The jaw gap they closed from (the approach opening the pick chose).
  double last_open_width() const { return last_open_width_; }
  Pose actual_world_from_tool() const;
  int moves() const { return moves_; }
  // How far the jaws closed at world_from_tool move while they lift the object (mm, + closing), or
  // nullopt when the object stays behind. Where it is set (the physics judge), the first move
  // after the jaws stopped on the object asks it: the jaws close on by that much, or, the object
  // gone, to the width they were sent to, as a force-limited gripper does. The width the cycle
  // reads after its lift then shows the slip. Unset, the jaws stay where they stopped (the ray
  // model alone cannot tell a slip).
  using LiftJudge = std::function<std::optional<double>(const Pose& world_from_tool)>;
  void set_lift_judge(LiftJudge judge) { lift_judge_ = std::move(judge); }

 private:
  robot::Joints joints_at(double t) const;

  const robot::MotionPlanner& planner_;
  const SimWorld& world_;
  Gripper gripper_;
  SimErrors errors_;
  std::mt19937 rng_;
  robot::PlannedMotion motion_;   // the current (or last) motion
  double motion_start_ = 0;
  Pose error_ = Pose::Identity(), previous_error_ = Pose::Identity();
  double now_ = 0, motion_seconds_ = 0, gripper_width_;
  int moves_ = 0;
  JawClosing last_closing_;
  GraspTruthCheck last_hold_;
  double last_open_width_ = 0;
  Pose last_close_pose_ = Pose::Identity();
  LiftJudge lift_judge_;
  bool lift_pending_ = false;       // the jaws stopped on the object and have not moved since
  double commanded_width_ = 0;      // the width the last close was sent to
  static constexpr double kGripperSeconds = 0.5;  // pneumatic jaws, open or close
};

class SimLaser : public robot::LineLaser {
 public:
  void set(bool on) override { on_ = on; }
  bool on() const { return on_; }

 private:
  bool on_ = false;
};

// Where the simulated camera's flange really is at a time, and the clock it runs on: the
// simulated robot's, or a real controller's reports against the wall clock (the controller
// emulator over a serial link).
struct CameraMount {
  std::function<Pose(double time_s)> actual_base_from_flange;
  std::function<double()> now;
  std::function<void(double seconds)> expose;  // a frame's exposure passes (a simulated clock advances)
};
CameraMount mount_on(SimRobot& robot);

class SimCamera : public robot::Camera {
 public:
  SimCamera(const SimWorld& world, CameraMount mount, const SimLaser& laser, RenderSettings render,
            double laser_timing_ms = 0);
  robot::Frame grab() override;
  double frame_period_s() const override { return 1.0 / 30.0; }
  int frames() const { return frames_; }
  const cv::Mat& last_true_mask() const { return last_mask_; }

 private:
  const SimWorld& world_;
  CameraMount mount_;
  const SimLaser& laser_;
  RenderSettings render_;
  double timing_s_;
  int frames_ = 0;
  cv::Mat last_mask_;
};

}  // namespace beamgrasp::sim
