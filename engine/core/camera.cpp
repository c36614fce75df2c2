#include "engine/core/camera.hpp"

#include "kernels/dispatch.hpp"

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

namespace beamgrasp {

CameraModel default_camera(bool with_distortion) {
  CameraModel cam;
  cam.width = 640;
  cam.height = 480;
  cam.K << 1150.0, 0.0, 319.5, 0.0, 1150.0, 239.5, 0.0, 0.0, 1.0;
  if (with_distortion) cam.dist = {-0.12, 0.18, 0.0004, -0.0003, 0.0};
  return cam;
}

kernels::ProjectionCamera projection_camera(const CameraModel& cam, const Pose& camera_from_world) {
  kernels::ProjectionCamera pc{};
  pc.fx = cam.fx();
  pc.fy = cam.fy();
  pc.cx = cam.cx();
  pc.cy = cam.cy();
  pc.k1 = cam.dist[0];
  pc.k2 = cam.dist[1];
  pc.p1 = cam.dist[2];
  pc.p2 = cam.dist[3];
  pc.k3 = cam.dist[4];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pc.R[3 * r + c] = camera_from_world(r, c);
    pc.t[r] = camera_from_world(r, 3);
  }
  pc.width = cam.width;
  pc.height = cam.height;
  return pc;
}

std::optional<Eigen::Vector2d> project(const CameraModel& cam, const Pose& camera_from_world,
                                       const Eigen::Vector3d& p_world, double min_depth) {
  return project(projection_camera(cam, camera_from_world), p_world, min_depth);
}

std::optional<Eigen::Vector2d> project(const kernels::ProjectionCamera& pc, const Eigen::Vector3d& p_world,
                                       double min_depth) {
  double c[3];
  kernels::world_to_camera(pc, p_world.x(), p_world.y(), p_world.z(), c);
  if (!(c[2] > min_depth)) return std::nullopt;
  Eigen::Vector2d uv;
  kernels::camera_to_pixel(pc, c, uv.x(), uv.y());
  return uv;
}


std::vector<Eigen::Vector2d> undistort_pixels(const CameraModel& cam, const std::vector<Eigen::Vector2d>& pixels) {
  return undistort_pixels(cam, pixels, kernels::active_kernels());
}

std::vector<Eigen::Vector2d> undistort_pixels(const CameraModel& cam, const std::vector<Eigen::Vector2d>& pixels,
                                              const kernels::KernelSet& k) {
  const size_t n = pixels.size();
  std::vector<Eigen::Vector2d> out(n);
  std::vector<double> xd(n), yd(n);
  for (size_t i = 0; i < n; ++i) {
    xd[i] = (pixels[i].x() - cam.cx()) / cam.fx();
    yd[i] = (pixels[i].y() - cam.cy()) / cam.fy();
  }
  if (!cam.has_distortion()) {
    for (size_t i = 0; i < n; ++i) out[i] = Eigen::Vector2d(xd[i], yd[i]);
    return out;
  }
  // Newton's method on the lens model (kernels/undistort.hpp); where it does not converge (far
  // outside the calibrated field), OpenCV's iteration.
  const kernels::LensTerms lens{cam.dist[0], cam.dist[1], cam.dist[2], cam.dist[3], cam.dist[4]};
  std::vector<double> x(n), y(n);
  std::vector<unsigned char> converged(n);
  k.undistort_normalised(lens, xd.data(), yd.data(), int(n), x.data(), y.data(), converged.data());
  std::vector<size_t> hard;
  for (size_t i = 0; i < n; ++i) {
    if (converged[i]) out[i] = Eigen::Vector2d(x[i], y[i]);
    else hard.push_back(i);
  }
  if (hard.empty()) return out;
  std::vector<cv::Point2d> in(hard.size()), norm;
  for (size_t i = 0; i < hard.size(); ++i) in[i] = {pixels[hard[i]].x(), pixels[hard[i]].y()};
  cv::Mat kk(3, 3, CV_64F), d(1, 5, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) kk.at<double>(r, c) = cam.K(r, c);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = cam.dist[i];
  cv::undistortPoints(in, norm, kk, d, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  for (size_t i = 0; i < hard.size(); ++i) out[hard[i]] = Eigen::Vector2d(norm[i].x, norm[i].y);
  return out;
}

Eigen::Vector3d pixel_ray(const CameraModel& cam, double u, double v) {
  const Eigen::Vector2d n = undistort_pixels(cam, {Eigen::Vector2d(u, v)})[0];
  return Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
}

}  // namespace beamgrasp
