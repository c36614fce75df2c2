#include "engine/core/camera.hpp"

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

namespace {

// Newton's method on the lens model of kernels::camera_to_pixel: distorted normalised coordinates
// (xd, yd) back to undistorted ones. Converges to rounding in 3-5 steps where OpenCV's fixed-point
// iteration, asked for 1e-12 px, runs its 100 iterations (80 us a laser frame, measured).
// Returns false when it does not converge (far outside the calibrated field).
bool undistort_newton(const CameraModel& cam, double xd, double yd, double& x, double& y) {
  const double k1 = cam.dist[0], k2 = cam.dist[1], p1 = cam.dist[2], p2 = cam.dist[3], k3 = cam.dist[4];
  x = xd;
  y = yd;
  for (int it = 0; it < 30; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dradial = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2);  // d radial / d r2
    const double fx = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x) - xd;
    const double fy = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y - yd;
    const double jxx = radial + 2.0 * x * x * dradial + 2.0 * p1 * y + 6.0 * p2 * x;
    const double jxy = 2.0 * x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
    const double jyy = radial + 2.0 * y * y * dradial + 6.0 * p1 * y + 2.0 * p2 * x;
    const double det = jxx * jyy - jxy * jxy;
    if (!(std::abs(det) > 1e-12)) return false;
    const double dx = (jyy * fx - jxy * fy) / det, dy = (jxx * fy - jxy * fx) / det;
    x -= dx;
    y -= dy;
    if (!(std::abs(x) < 1e3 && std::abs(y) < 1e3)) return false;
    if (std::abs(dx) + std::abs(dy) < 1e-15 * (1.0 + std::abs(x) + std::abs(y))) return true;
  }
  return false;
}

}  // namespace

std::vector<Eigen::Vector2d> undistort_pixels(const CameraModel& cam, const std::vector<Eigen::Vector2d>& pixels) {
  std::vector<Eigen::Vector2d> out(pixels.size());
  std::vector<size_t> hard;  // where Newton did not converge: OpenCV's iteration
  for (size_t i = 0; i < pixels.size(); ++i) {
    const double xd = (pixels[i].x() - cam.cx()) / cam.fx(), yd = (pixels[i].y() - cam.cy()) / cam.fy();
    if (!cam.has_distortion()) {
      out[i] = Eigen::Vector2d(xd, yd);
      continue;
    }
    double x, y;
    if (undistort_newton(cam, xd, yd, x, y)) out[i] = Eigen::Vector2d(x, y);
    else hard.push_back(i);
  }
  if (hard.empty()) return out;
  std::vector<cv::Point2d> in(hard.size()), norm;
  for (size_t i = 0; i < hard.size(); ++i) in[i] = {pixels[hard[i]].x(), pixels[hard[i]].y()};
  cv::Mat k(3, 3, CV_64F), d(1, 5, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) k.at<double>(r, c) = cam.K(r, c);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = cam.dist[i];
  cv::undistortPoints(in, norm, k, d, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  for (size_t i = 0; i < hard.size(); ++i) out[hard[i]] = Eigen::Vector2d(norm[i].x, norm[i].y);
  return out;
}

Eigen::Vector3d pixel_ray(const CameraModel& cam, double u, double v) {
  const Eigen::Vector2d n = undistort_pixels(cam, {Eigen::Vector2d(u, v)})[0];
  return Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
}

}  // namespace beamgrasp
