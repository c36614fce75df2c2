#include "robot/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "robot/sim/capture_renderer.hpp"

namespace beamgrasp::sim {

robot::Calibration RigAsBuilt::as_calibration() const {
  robot::Calibration c;
  c.camera = camera;
  c.robot_from_world = robot_from_world;
  c.flange_from_camera = flange_from_camera;
  c.flange_from_tool = flange_from_tool;
  c.laser_plane_in_camera = laser_plane_in_camera;
  c.laser_origin_in_camera = laser_origin_in_camera;
  return c;
}

RigAsBuilt rig_as_built(const robot::ArmKinematics& arm, bool lens_distortion, unsigned build_seed) {
  RigAsBuilt r;
  r.camera = default_camera(lens_distortion);
  r.robot_from_world = default_robot_from_world();
  r.flange_from_camera = arm.fixed_frame("flange", "camera");
  r.flange_from_laser = arm.fixed_frame("flange", "laser");
  r.flange_from_tool = arm.fixed_frame("flange", "tool");
  if (build_seed != 0) {
    std::mt19937 rng(build_seed * 97u + 5u);
    r.flange_from_camera = r.flange_from_camera * random_pose_error(rng, 2.0, 1.0);
    r.flange_from_laser = r.flange_from_laser * random_pose_error(rng, 1.0, 0.5);
    r.robot_from_world = r.robot_from_world * random_pose_error(rng, 3.0, 0.5);
    // The table stays level: keep the world's z up (a tilted table would tilt the scene).
    const Eigen::Vector3d z = r.robot_from_world.block<3, 1>(0, 2);
    const Eigen::Matrix3d fix = Eigen::Quaterniond::FromTwoVectors(z, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    r.robot_from_world.topLeftCorner<3, 3>() = fix * r.robot_from_world.topLeftCorner<3, 3>();
    r.robot_from_world(2, 3) = 0.0;
  }
  // The light fans out in the laser frame's x-z plane: its normal is the laser frame's y axis.
  const Pose camera_from_laser = rigid_inverse(r.flange_from_camera) * r.flange_from_laser;
  const Eigen::Vector3d origin = camera_from_laser.topRightCorner<3, 1>();
  const Eigen::Vector3d normal = camera_from_laser.block<3, 1>(0, 1).normalized();
  r.laser_plane_in_camera << normal, -normal.dot(origin);
  r.laser_origin_in_camera = origin;
  return r;
}

Pose random_pose_error(std::mt19937& rng, double mm, double deg) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double rad = deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d t(mm * n(rng), mm * n(rng), mm * n(rng));
  const Eigen::Vector3d w(rad * n(rng), rad * n(rng), rad * n(rng));
  Pose p = Pose::Identity();
  if (w.norm() > 0) p.topLeftCorner<3, 3>() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  p.topRightCorner<3, 1>() = t;
  return p;
}

SimWorld::SimWorld(RigAsBuilt rig, TriangleMesh object, const Pose& world_from_object, std::optional<Checkerboard> board)
    : rig_(std::move(rig)),
      object_(std::move(object)),
      object_in_world_(transformed(object_, world_from_object)),
      world_from_object_(world_from_object),
      scene_(object_in_world_, board) {}

JawClosing SimWorld::close_jaws(const Pose& world_from_tool, const Gripper& g, double opening,
                                double target_width) const {
  // Rays from each pad's sample points along the closing axis find how far each jaw travels before
  // it meets the object. The jaws are coupled: the first to touch pushes the object until the
  // other touches too, so the stop width is opening minus both free travels.
  JawClosing out;
  const Eigen::Matrix3d r = world_from_tool.topLeftCorner<3, 3>();
  const Eigen::Vector3d y = r.col(1);
  double free_travel[2] = {1e9, 1e9};
  const int n = 7;
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;  // jaw 0 sits at -y, closing along +y
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) {
        const double x = (i / double(n - 1) - 0.5) * g.jaw_width;
        const double z = -(k / double(n - 1)) * g.jaw_length;
        const Eigen::Vector3d start = transform_point(world_from_tool, Eigen::Vector3d(x, sign * opening / 2, z));
        const RayHit h = scene_.rays().intersect(start, -sign * y, 0.0, opening);
        if (h.hit && h.tag == SimScene::kObjectTag) free_travel[side] = std::min(free_travel[side], h.t);
      }
  }
  out.touched[0] = free_travel[0] < opening;
  out.touched[1] = free_travel[1] < opening;
  if (out.touched[0] && out.touched[1]) {
    out.width = std::max(target_width, opening - free_travel[0] - free_travel[1]);
    out.object_shift = std::abs(free_travel[0] - free_travel[1]) / 2;
    if (out.width <= target_width) out.touched[0] = out.touched[1] = false;  // the object is thinner
  } else {
    out.width = target_width;  // nothing between the jaws on one side: they close fully
  }
  return out;
}

}  // namespace beamgrasp::sim
