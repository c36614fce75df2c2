// The camera model of a capture: OpenCV pinhole with five distortion coefficients.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "engine/core/pose.hpp"
#include "kernels/camera_project.hpp"
#include "kernels/dispatch.hpp"

namespace beamgrasp {

struct CameraModel {
  int width = 0, height = 0;          // px
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // row-major in files
  std::array<double, 5> dist{};       // k1, k2, p1, p2, k3 (OpenCV order); zeros = none

  double fx() const { return K(0, 0); }
  double fy() const { return K(1, 1); }
  double cx() const { return K(0, 2); }
  double cy() const { return K(1, 2); }
  bool has_distortion() const {
    for (double d : dist) if (d != 0.0) return true;
    return false;
  }
};

// The paper's camera: a Dragonfly2 (640 x 480) with an 8.5 mm lens, fx = fy ~ 1150 px.
CameraModel default_camera(bool with_distortion);

// The kernel's flat view of a camera at a pose.
kernels::ProjectionCamera projection_camera(const CameraModel& cam, const Pose& camera_from_world);

// Projects a world point; nullopt when it is not more than min_depth in front of the camera.
std::optional<Eigen::Vector2d> project(const CameraModel& cam, const Pose& camera_from_world,
                                       const Eigen::Vector3d& p_world, double min_depth = 1.0);
// The same with the camera prepared once (projection_camera), for many points.
std::optional<Eigen::Vector2d> project(const kernels::ProjectionCamera& pc, const Eigen::Vector3d& p_world,
                                       double min_depth = 1.0);

// Normalised image coordinates (x/z, y/z) of distorted pixels: the inverse of the lens model to
// rounding (Newton's method; cv::undistortPoints iterated to 1e-12 px where Newton fails), or the
// plain pinhole inverse when there is no distortion.
std::vector<Eigen::Vector2d> undistort_pixels(const CameraModel& cam, const std::vector<Eigen::Vector2d>& pixels);
// The same with the kernel set `k` (its undistort_normalised; every set gives identical points).
std::vector<Eigen::Vector2d> undistort_pixels(const CameraModel& cam, const std::vector<Eigen::Vector2d>& pixels,
                                              const kernels::KernelSet& k);

// The unit ray direction (camera frame) through pixel (u, v), undoing the lens distortion.
Eigen::Vector3d pixel_ray(const CameraModel& cam, double u, double v);

}  // namespace beamgrasp
