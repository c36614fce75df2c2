// Motions that can be trusted: every move is planned in full, checked densely along its path
// (joint limits, singular or branch-flipping steps, the camera, laser housing, gripper and arm
// links clear of the table), and timed from joint speed and acceleration limits, before anything
// moves.
#pragma once

#include <string>
#include <vector>

#include "robot/arm/kinematics.hpp"
#include "robot/interfaces.hpp"

namespace beamgrasp::robot {

struct MotionLimits {
  Joints max_velocity{1.6, 1.6, 1.6, 3.0, 3.0, 3.0};       // rad/s (F3-like: ~90 deg/s at the base)
  Joints max_acceleration{3.0, 3.0, 3.0, 6.0, 6.0, 6.0};   // rad/s^2
  double speed_fraction = 0.5;          // of the maxima, as an operator sets a cautious speed
  double linear_speed = 150.0;          // mm/s, straight-line moves' default
  double linear_acceleration = 500.0;   // mm/s^2
  double step_mm = 1.0;                 // straight-line path samples
  double step_deg = 1.0;
  double joint_step_rad = 0.02;         // joint-move samples (largest joint change per sample)
  double max_joint_jump_rad = 0.15;     // per 1 mm straight-line step: more is a singularity or flip
  double link_clearance_mm = 40.0;      // arm link centre lines above the table (link radius)
  double housing_clearance_mm = 5.0;    // camera, laser housing, gripper body above the table
  double finger_clearance_mm = 0.0;     // the fingertips may come down to the table, not into it
};

// The parts on the flange that must stay above the table: points in the flange frame, each with
// the clearance it needs. The fingers' points are placed for a jaw gap of `open_at` and move by
// `inward` (flange frame, per mm the gap closes) at a narrower one: a part low on the table may
// need the jaws opened only so far on the way in (Grasp::approach_opening).
struct FlangeBody {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> clearance;
  std::vector<Eigen::Vector3d> inward;  // (points) zero off the fingers; empty: nothing moves
  double open_at = 0;                   // mm
  // The point i with the jaws `opening` apart (opening <= 0: as placed).
  Eigen::Vector3d point(size_t i, double opening) const;
};
// Camera and laser housings and the gripper (palm and open fingers) of the default rig.
FlangeBody default_flange_body(const Pose& flange_from_camera, const Pose& flange_from_laser,
                               const Pose& flange_from_tool, double max_opening, const MotionLimits& limits);

struct PlannedMotion {
  std::vector<Joints> path;    // samples from the start joints to the target joints
  std::vector<double> s;       // path parameter of each sample, 0..1 (arc length for straight moves)
  double duration = 0;         // s
  double accel_time = 0;       // s of the trapezoid's ramps (each)
  MotionKind kind = MotionKind::Joint;
  Joints at(double fraction) const;  // joints at path parameter fraction (0..1)
  double fraction_at(double t) const;  // path parameter at t seconds into the motion
};

class MotionPlanner {
 public:
  MotionPlanner(const ArmKinematics& arm, const Pose& robot_from_world, FlangeBody body, MotionLimits limits = {});

  // Joints for base_from_flange on the IK branch nearest `current`; nullopt when unreachable
  // within the joint limits. random_seeds: how many of the fixed pseudo-random seeds to try after
  // the structured ones (fewer answers "unreachable" sooner, and may miss an odd branch).
  std::optional<Joints> solve(const Pose& base_from_flange, const Joints& current, int random_seeds = 40) const;
  // Plans and checks a move; throws MotionError naming `name` and what failed. jaw_opening: the
  // gap the fingers stand at during the move (0: fully open, the body as placed).
  PlannedMotion plan(const Joints& from, const Pose& base_from_flange, MotionKind kind, const std::string& name,
                     double speed_mm_s = 0, double jaw_opening = 0) const;
  // Whether the arm and everything on its flange clear the table at q; `why` says what does not.
  bool clear_of_table(const Joints& q, std::string* why = nullptr, double jaw_opening = 0) const;

  const ArmKinematics& arm() const { return arm_; }
  const MotionLimits& limits() const { return limits_; }

 private:
  const ArmKinematics& arm_;
  Pose world_from_robot_;
  FlangeBody body_;
  MotionLimits limits_;
};

// Time for a rest-to-rest trapezoid over distance d at speed v and acceleration a, and the
// distance covered t seconds in.
double trapezoid_time(double d, double v, double a);
double trapezoid_distance(double t, double d, double v, double a);

// Seconds of a joint move from `from` to `to` (every joint on one normalised trapezoid, as
// MotionPlanner::plan moves them), and its ramps' time in accel_time when given.
double joint_move_seconds(const MotionLimits& limits, const Joints& from, const Joints& to, double* accel_time = nullptr);

// Base_from_flange poses that differ only in a roll about the tool's z axis by 180 degrees (the
// parallel jaws' symmetry): the same grasp.
Pose jaw_flipped(const Pose& world_from_tool);

}  // namespace beamgrasp::robot
