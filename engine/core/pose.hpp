// Rigid poses: 4x4 homogeneous matrices, A_from_B maps coordinates in B to A (capture-format.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace beamgrasp {

using Pose = Eigen::Matrix4d;

inline Eigen::Vector3d transform_point(const Pose& a_from_b, const Eigen::Vector3d& p_b) {
  return a_from_b.topLeftCorner<3, 3>() * p_b + a_from_b.topRightCorner<3, 1>();
}

inline Eigen::Vector3d rotate_vector(const Pose& a_from_b, const Eigen::Vector3d& v_b) {
  return a_from_b.topLeftCorner<3, 3>() * v_b;
}

// Inverse of a rigid pose (rotation transposed), exact for orthonormal rotations.
inline Pose rigid_inverse(const Pose& a_from_b) {
  Pose b_from_a = Pose::Identity();
  const Eigen::Matrix3d r = a_from_b.topLeftCorner<3, 3>();
  b_from_a.topLeftCorner<3, 3>() = r.transpose();
  b_from_a.topRightCorner<3, 1>() = -r.transpose() * a_from_b.topRightCorner<3, 1>();
  return b_from_a;
}

inline Pose make_pose(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Pose p = Pose::Identity();
  p.topLeftCorner<3, 3>() = r;
  p.topRightCorner<3, 1>() = t;
  return p;
}

// True when the rotation part is orthonormal within tol and has determinant +1, and the last row
// is (0, 0, 0, 1).
bool is_rigid(const Pose& pose, double tol = 1e-6);

// The camera pose (camera_from_world) of a pinhole at `eye` looking at `target`. The image's x axis
// is horizontal (world z has no component along it) and the image's down direction points down in
// the world; looking straight down, the image x axis is world +x.
Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

// The rotation nearest `m` in the Frobenius norm (its polar factor, by SVD; a reflection is turned
// into the nearest rotation): for averaged rotations and for calibrations printed to 6-7 digits.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m);

// Camera centre in world coordinates of a camera_from_world pose.
inline Eigen::Vector3d camera_centre(const Pose& camera_from_world) {
  return rigid_inverse(camera_from_world).topRightCorner<3, 1>();
}

}  // namespace beamgrasp
