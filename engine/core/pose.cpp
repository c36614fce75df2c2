#include "engine/core/pose.hpp"

#include <cmath>

#include <Eigen/SVD>

namespace beamgrasp {

bool is_rigid(const Pose& pose, double tol) {
  if (!pose.allFinite()) return false;
  if (std::abs(pose(3, 0)) > tol || std::abs(pose(3, 1)) > tol || std::abs(pose(3, 2)) > tol ||
      std::abs(pose(3, 3) - 1.0) > tol)
    return false;
  const Eigen::Matrix3d r = pose.topLeftCorner<3, 3>();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > tol) return false;
  return std::abs(r.determinant() - 1.0) <= tol;
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) *= -1;
    r = u * svd.matrixV().transpose();
  }
  return r;
}

Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) {
    // Looking straight up or down: pick world +x for the image x axis (then image down is -y).
    x = Eigen::Vector3d::UnitX();
    x = (x - x.dot(z) * z).normalized();
  } else {
    x.normalize();
  }
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d world_r_camera;
  world_r_camera.col(0) = x;
  world_r_camera.col(1) = y;
  world_r_camera.col(2) = z;
  return rigid_inverse(make_pose(world_r_camera, eye));
}

}  // namespace beamgrasp
