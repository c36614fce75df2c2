#include "robot/acquisition_plan.hpp"

#include <cmath>
#include <numbers>

namespace beamgrasp::robot {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

AcquisitionPlan arm_acquisition_plan() {
  AcquisitionPlan p;
  p.elevation_deg = 60.0;
  p.scan_offset = -100.0;
  return p;
}

Pose overview_pose(const AcquisitionPlan& plan) {
  return look_at(Eigen::Vector3d(0, 0, plan.overview_height), Eigen::Vector3d::Zero());
}

std::vector<Pose> view_poses(const AcquisitionPlan& plan, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d target(centre.x(), centre.y(), plan.target_height);
  std::vector<Pose> poses{look_at(target + Eigen::Vector3d(0, 0, plan.view_range), target)};
  const double el = plan.elevation_deg * kDeg;
  for (double az_deg : plan.azimuths_deg) {
    const double az = az_deg * kDeg;
    const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    poses.push_back(look_at(target + plan.view_range * dir, target));
  }
  return poses;
}

Workspace workspace_around(const AcquisitionPlan& plan, const Eigen::Vector3d& centre) {
  Workspace w;
  w.min = Eigen::Vector3d(centre.x() - plan.workspace_size / 2, centre.y() - plan.workspace_size / 2, 0);
  w.max = Eigen::Vector3d(centre.x() + plan.workspace_size / 2, centre.y() + plan.workspace_size / 2, plan.workspace_size);
  return w;
}

Pose laser_scan_pose(const AcquisitionPlan& plan, double x_plane, double y_centre) {
  const Eigen::Vector3d eye(x_plane - plan.scan_offset, y_centre, plan.scan_height);
  return look_at(eye, Eigen::Vector3d(x_plane, y_centre, 0.0));
}

}  // namespace beamgrasp::robot
