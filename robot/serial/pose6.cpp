#include "robot/serial/pose6.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace beamgrasp::robot {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

Pose6 pose6_of(const Pose& p) {
  const Eigen::Matrix3d r = p.topLeftCorner<3, 3>();
  // ZYX Euler angles; at ry = +-90 degrees rx and rz share one axis: put it all in rz.
  const double ry = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  double rx, rz;
  if (std::abs(r(2, 0)) < 1.0 - 1e-12) {
    rx = std::atan2(r(2, 1), r(2, 2));
    rz = std::atan2(r(1, 0), r(0, 0));
  } else {
    rx = 0;
    rz = std::atan2(-r(0, 1), r(1, 1));
  }
  return {p(0, 3), p(1, 3), p(2, 3), rx / kDeg, ry / kDeg, rz / kDeg};
}

Pose pose_of(const Pose6& p) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(p[5] * kDeg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(p[4] * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(p[3] * kDeg, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return make_pose(r, Eigen::Vector3d(p[0], p[1], p[2]));
}

}  // namespace beamgrasp::robot
