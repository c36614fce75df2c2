#include "robot/acquisition_plan.hpp"

#include <algorithm>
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

AcquisitionPlan widened_for_scene(const AcquisitionPlan& plan, double disc_mm, const Eigen::Vector2d& disc_centre) {
  AcquisitionPlan p = plan;
  p.workspace_size = std::max(plan.workspace_size, disc_mm + 20.0);
  // The views stand back 1.3 times as far and 10 degrees higher (the arm's reach allows no
  // further back at the paper's elevation, and higher views see more of a wide cube from above);
  // the laser sweep keeps its height, its stripe as long as the disc is wide.
  p.view_range = plan.view_range * 1.3;
  p.elevation_deg = std::min(plan.elevation_deg + 10.0, 80.0);
  // The sweep's far end lies up to disc/2 further from the base than the paper's: the camera comes
  // nearer over the stripe (still beyond it, looking back) to stay within reach there.
  p.scan_offset = plan.scan_offset * 0.6;
  p.overview_x = disc_centre.x();
  p.overview_y = disc_centre.y();
  return p;
}

Pose overview_pose(const AcquisitionPlan& plan) {
  const Eigen::Vector3d below(plan.overview_x, plan.overview_y, 0);
  return look_at(below + Eigen::Vector3d(0, 0, plan.overview_height), below);
}

Pose circle_view_pose(const AcquisitionPlan& plan, const Eigen::Vector3d& centre, size_t k, double elevation_deg,
                      double range) {
  const Eigen::Vector3d target(centre.x(), centre.y(), plan.target_height);
  const double el = elevation_deg * kDeg, az = plan.azimuths_deg.at(k) * kDeg;
  const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  return look_at(target + range * dir, target);
}

std::vector<Pose> view_poses(const AcquisitionPlan& plan, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d target(centre.x(), centre.y(), plan.target_height);
  std::vector<Pose> poses{look_at(target + Eigen::Vector3d(0, 0, plan.view_range), target)};
  for (size_t k = 0; k < plan.azimuths_deg.size(); ++k)
    poses.push_back(circle_view_pose(plan, centre, k, plan.elevation_deg, plan.view_range));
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
