// A view that does not care about the camera's roll about its optical axis (a silhouette, a
// calibration board seen square-on enough) can take another roll when the wrist cannot reach the
// planned one. Both the acquisition and the calibration try rolls this way.
#pragma once

#include <initializer_list>
#include <numbers>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "engine/core/pose.hpp"
#include "robot/motion.hpp"
#include "robot/serial/robot_error.hpp"

namespace beamgrasp::robot {

// camera_from_world with the camera frame rotated by `deg` about its own z (the optical axis).
inline Pose rolled_about_optical_axis(const Pose& camera_from_world, double deg) {
  Pose r = Pose::Identity();
  r.topLeftCorner<3, 3>() = Eigen::AngleAxisd(deg * (std::numbers::pi / 180.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return r * camera_from_world;
}

// For each extra roll in order, calls reach(rolled_about_optical_axis(camera_from_world,
// roll_deg + extra)), which throws MotionError when the arm cannot take it. Returns the first extra
// roll that was reached, or nullopt with *why set to the last refusal.
template <class Reach>
std::optional<double> first_reachable_roll(const Pose& camera_from_world, double roll_deg,
                                           std::initializer_list<double> extras, Reach&& reach, std::string* why) {
  for (double extra : extras) {
    try {
      reach(rolled_about_optical_axis(camera_from_world, roll_deg + extra));
      return extra;
    } catch (const MotionError& e) {
      *why = e.what();
    }
  }
  return std::nullopt;
}

}  // namespace beamgrasp::robot
