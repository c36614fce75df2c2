#include "robot/view_candidates.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Geometry>

namespace beamgrasp::robot {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

std::string label(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}
}  // namespace

std::vector<Pose> turned_sweep(const AcquisitionPlan& plan, const Eigen::Vector3d& centre, double half_span,
                               double heading_deg, double roll_deg) {
  // world' = T world: the rig rolled about the line (x, centre.y, 0), then turned about the
  // vertical through the centre; camera_from_world' = camera_from_world T^-1.
  const Eigen::Vector3d c(centre.x(), centre.y(), 0.0);
  auto about = [&](const Eigen::Vector3d& axis, double deg) {
    Pose R = Pose::Identity();
    R.topLeftCorner<3, 3>() = Eigen::AngleAxisd(deg * kDeg, axis).toRotationMatrix();
    R.topRightCorner<3, 1>() = c - R.topLeftCorner<3, 3>() * c;
    return R;
  };
  const Pose T_inv = rigid_inverse(about(Eigen::Vector3d::UnitZ(), heading_deg) * about(Eigen::Vector3d::UnitX(), roll_deg));
  std::vector<Pose> frames;
  const int n = std::max(1, int(std::floor(2 * half_span / plan.laser_spacing)) + 1);
  for (int i = 0; i < n; ++i)
    frames.push_back(laser_scan_pose(plan, centre.x() - half_span + i * plan.laser_spacing, centre.y()) * T_inv);
  return frames;
}

std::vector<ViewCandidate> candidate_views(const AcquisitionPlan& plan, const Eigen::Vector3d& centre,
                                           double half_span, const CandidateSpace& space) {
  std::vector<ViewCandidate> out;
  const Eigen::Vector3d target(centre.x(), centre.y(), plan.target_height);
  for (double range : space.ranges_mm)
    for (double el_deg : space.elevations_deg)
      for (double az_deg = -180.0; az_deg < 180.0 - 1e-9; az_deg += space.azimuth_step_deg) {
        const double el = el_deg * kDeg, az = az_deg * kDeg;
        const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        ViewCandidate v;
        v.kind = ViewCandidate::Kind::Silhouette;
        v.name = label("view elevation %.0f azimuth %.0f range %.0f", el_deg, az_deg, range);
        v.poses = {look_at(target + range * dir, target)};
        out.push_back(std::move(v));
      }
  for (double heading : space.sweep_headings_deg)
    for (double roll : space.sweep_rolls_deg) {
      if (std::abs(heading) < 1e-9 && std::abs(roll) < 1e-9) continue;  // the plan's own sweep
      ViewCandidate v;
      v.kind = ViewCandidate::Kind::LaserSweep;
      v.name = label("laser sweep heading %.0f roll %.0f", heading, roll);
      AcquisitionPlan spaced = plan;
      spaced.laser_spacing = space.sweep_spacing_mm;
      v.poses = turned_sweep(spaced, centre, half_span, heading, roll);
      out.push_back(std::move(v));
    }
  return out;
}

std::vector<ViewCandidate> pad_sweeps(const AcquisitionPlan& plan, const Eigen::Vector3d& pad,
                                      const Eigen::Vector3d& normal, const Eigen::Vector3d& light_in_camera,
                                      double half_span, const std::string& name, const CandidateSpace& space,
                                      double facing_cos) {
  std::vector<ViewCandidate> out;
  AcquisitionPlan spaced = plan;
  spaced.laser_spacing = space.sweep_spacing_mm;
  for (double heading : space.sweep_headings_deg)
    for (double roll : space.sweep_rolls_deg) {
      if (std::abs(roll) < 1e-9) continue;  // unrolled, the light grazes every vertical face
      std::vector<Pose> frames = turned_sweep(spaced, pad, half_span, heading, roll);
      const Pose& middle = frames[frames.size() / 2];
      const Pose world_from_camera = rigid_inverse(middle);
      const Eigen::Vector3d eye = camera_centre(middle), light = transform_point(world_from_camera, light_in_camera);
      if ((eye - pad).normalized().dot(normal) < facing_cos || (light - pad).normalized().dot(normal) < facing_cos)
        continue;
      ViewCandidate v;
      v.kind = ViewCandidate::Kind::LaserSweep;
      v.name = name + label(" sweep heading %.0f roll %.0f", heading, roll);
      v.poses = std::move(frames);
      out.push_back(std::move(v));
    }
  return out;
}

}  // namespace beamgrasp::robot
