// The Rig's devices over a robot bridge (docs/robot-bridge.md): any arm, camera and laser that a
// small program of the user's drives, spoken to over a BridgeLink. Poses cross the link as the
// tool's (robot_from_tool, the grasp format's frames); every move is first planned and checked with
// the host's arm model, as on the serial driver, so a refused move leaves the arm where it is.
#pragma once

#include <optional>
#include <string>

#include "robot/bridge/bridge_link.hpp"
#include "robot/interfaces.hpp"
#include "robot/motion.hpp"

namespace beamgrasp::robot {

// What the bridge said of itself in its hello reply.
struct BridgeHello {
  std::string bridge;           // its name and version
  double frame_period_s = 1.0 / 30.0;
  bool reports_verdict = false;  // it answers "verdict" (a simulator's judge of the hold)
};

// Sends hello (the protocol version, this program's version, the tool on the flange and the
// gripper's opening) and checks the reply. Throws ProtocolError for another protocol version.
BridgeHello say_hello(BridgeLink& link, const Pose& flange_from_tool, double max_opening);

class BridgeRobot : public Robot {
 public:
  // home: the joints the arm model starts its IK from (the arm's rest pose).
  BridgeRobot(BridgeLink& link, const MotionPlanner& planner, const Pose& flange_from_tool, double max_opening,
              double grip_force_n, const Joints& home);

  void move(const Pose& base_from_flange, MotionKind kind, const std::string& name, double speed_mm_s = 0,
            bool wait = true) override;
  void wait_until_stopped() override;
  double close_gripper(double width_mm) override;
  void open_gripper(double width_mm) override;
  RobotState state() override;
  Pose flange_at(double time_s) override;  // "pose" at the time; a bridge without history answers now
  bool stop() override;                    // "stop", retried until confirmed, within the deadline
  double motion_seconds() const override { return motion_seconds_; }

 private:
  Pose flange_of(const nlohmann::json& reply, const std::string& op) const;
  void account(const nlohmann::json& reply, double host_seconds);

  BridgeLink& link_;
  const MotionPlanner& planner_;
  Pose flange_from_tool_, tool_from_flange_;
  double max_opening_, grip_force_n_;
  Joints joints_;
  bool moving_ = false;
  double motion_seconds_ = 0;
  double move_started_ = 0;  // host seconds, of a move that did not wait
  std::optional<double> pending_seconds_;  // what that move's reply said it takes
};

// Frames from the bridge's camera: a PNG file it wrote (its path) or inline base64 PNG, within the
// README's image limits. A colour frame with the laser off is turned gray, as the cycle expects.
class BridgeCamera : public Camera {
 public:
  BridgeCamera(BridgeLink& link, double frame_period_s, const bool& laser_on);
  Frame grab() override;
  double frame_period_s() const override { return frame_period_s_; }

 private:
  BridgeLink& link_;
  double frame_period_s_;
  const bool& laser_on_;
};

class BridgeLaser : public LineLaser {
 public:
  explicit BridgeLaser(BridgeLink& link) : link_(link) {}
  void set(bool on) override;
  const bool& on() const { return on_; }

 private:
  BridgeLink& link_;
  bool on_ = false;
};

}  // namespace beamgrasp::robot
