// What the acquisition and pick sequences need from the hardware (libfranka's split of a Robot
// from its model): a Robot that moves its flange and works the gripper, a Camera that grabs a frame,
// a LineLaser that turns on and off, and the Rig that joins them with the calibration. The sequences in
// robot/cycle/ are written once against these; robot/sim/ and robot/serial/ implement them.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "engine/core/pose.hpp"
#include "robot/arm/kinematics.hpp"
#include "robot/rig_calibration.hpp"

namespace beamgrasp::robot {

class MotionPlanner;

enum class MotionKind { Joint, Straight };

struct RobotState {
  Pose base_from_flange = Pose::Identity();  // as the controller reports it (mm)
  Joints joints{};
  double gripper_width = 0;                  // mm between the jaws
  bool moving = false;
  double time_s = 0;                         // the robot's clock
};

class Robot {
 public:
  virtual ~Robot() = default;
  // Moves the flange to base_from_flange (joint-interpolated, or a straight line at speed_mm_s; 0
  // means the robot's default). Returns once it has stopped, or at once when wait is false (a
  // laser sweep grabs frames while the arm moves). Throws MotionError naming the move when it is
  // unreachable or unsafe, before anything moves.
  virtual void move(const Pose& base_from_flange, MotionKind kind, const std::string& name, double speed_mm_s = 0,
                    bool wait = true) = 0;
  virtual void wait_until_stopped() = 0;
  // Closes the jaws towards width_mm; returns the width where they stopped (on the object, or at
  // width_mm with nothing between them).
  virtual double close_gripper(double width_mm) = 0;
  virtual void open_gripper(double width_mm) = 0;
  virtual RobotState state() = 0;
  // The reported flange pose at a recent time on the robot's clock (a frame's time stamp during a
  // sweep); a controller that keeps no history answers with its pose now.
  virtual Pose flange_at(double time_s) = 0;
  // Stops motion now. Returns true only when the robot confirmed that it stopped (a simulated arm
  // always does; a controller must answer within a deadline); false means the arm may still move.
  virtual bool stop() = 0;
  // Seconds spent moving so far (the cycle's motion time).
  virtual double motion_seconds() const = 0;
};

struct Frame {
  cv::Mat image;   // 8-bit gray (laser off) or BGR (laser on)
  double time_s;   // on the robot's clock, at mid-exposure
};

class Camera {
 public:
  virtual ~Camera() = default;
  virtual Frame grab() = 0;
  virtual double frame_period_s() const = 0;
};

class LineLaser {
 public:
  virtual ~LineLaser() = default;
  virtual void set(bool on) = 0;
};

// The flange pose that puts the camera (tool) at world_from_camera (world_from_tool), by the
// calibration's frames.
Pose flange_for_camera(const Calibration& cal, const Pose& world_from_camera);
Pose flange_for_tool(const Calibration& cal, const Pose& world_from_tool);

// The arm's geometry and what calibration found, with the devices.
struct Rig {
  Robot& robot;
  Camera& camera;
  LineLaser& laser;
  const MotionPlanner& planner;  // the arm (base -> flange), its limits and clearance checks
  Calibration calibration;

  // The flange pose that puts the camera (tool) at world_from_camera (world_from_tool).
  Pose flange_for_camera(const Pose& world_from_camera) const;
  Pose flange_for_tool(const Pose& world_from_tool) const;
  // The camera pose implied by a reported flange pose.
  Pose camera_from_world(const Pose& base_from_flange) const;
};

}  // namespace beamgrasp::robot
