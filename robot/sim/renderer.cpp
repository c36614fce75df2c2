#include "robot/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/calib3d.hpp>
#include <tbb/parallel_for.h>

namespace beamgrasp::sim {

namespace {

TriangleMesh square(double half, double z) {
  TriangleMesh m;
  m.vertices = {{-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// Scene lighting constants: the LED's falloff is normalised at this range.
constexpr double kReferenceRange = 300.0;
constexpr double kAmbient = 0.25;  // room light: no face the camera sees is black

}  // namespace


int Checkerboard::colour_at(double x, double y) const {
  // Square (a, b), a in 0..cols, b in 0..rows, spans x in [x0 + (a-1)s, x0 + a s] and
  // y in [y0 - b s, y0 - (b-1) s]; black when a + b is even.
  const auto& board = spec;
  const double fa = (x - board.first_corner.x()) / board.square + 1.0;
  const double fb = (board.first_corner.y() - y) / board.square + 1.0;
  const double margin = white_border / board.square;
  const int cols = board.cols, rows = board.rows;
  if (fa < -margin || fa > cols + 1 + margin || fb < -margin || fb > rows + 1 + margin) return -1;
  if (fa < 0 || fa >= cols + 1 || fb < 0 || fb >= rows + 1) return 1;
  const int a = int(std::floor(fa)), b = int(std::floor(fb));
  return (a + b) % 2 == 0 ? 0 : 1;
}

const Surface& SimScene::surface_at(int tag, const Eigen::Vector3d& p) const {
  if (board_ && tag == kPadTag) {
    const int c = board_->colour_at(p.x(), p.y());
    if (c == 0) return ink_;
    if (c == 1) return paper_;
  }
  return surfaces_[tag];
}

SimScene::SimScene(const TriangleMesh& object_in_world, std::optional<Checkerboard> board) : board_(board) {
  surfaces_[kObjectTag] = {0.62, 0.65, 0.25, 40.0};  // machined steel, grey
  surfaces_[kPadTag] = {0.035, 0.20, 0.02, 10.0};    // black pad (the laser still shows on it)
  surfaces_[kTableTag] = {0.45, 0.45, 0.02, 10.0};   // table beyond the pad
  if (!object_in_world.triangles.empty()) rays_.add_mesh(object_in_world, kObjectTag);
  rays_.add_mesh(square(500.0, 0.0), kPadTag);       // pad top at z = 0, 1 m square
  rays_.add_mesh(square(3000.0, -2.0), kTableTag);   // the table around it, 2 mm lower
  rays_.commit();
}

const std::vector<Eigen::Vector3f>& SimScene::ray_grid(const CameraModel& cam, int ss) const {
  for (const auto& g : grids_)
    if (g.supersample == ss && g.camera.width == cam.width && g.camera.height == cam.height &&
        g.camera.K == cam.K && g.camera.dist == cam.dist)
      return g.rays;
  const int w = cam.width * ss, h = cam.height * ss;
  RayGrid& grid = grids_.emplace_back();
  grid.camera = cam;
  grid.supersample = ss;
  grid.rays.assign(size_t(w) * h, Eigen::Vector3f::Zero());
  std::vector<Eigen::Vector2d> px(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      // Sub-pixel sample centres; pixel centres are at integer coordinates.
      px[size_t(y) * w + x] = Eigen::Vector2d((x + 0.5) / ss - 0.5, (y + 0.5) / ss - 0.5);
  const std::vector<Eigen::Vector2d> norm = undistort_pixels(cam, px);
  for (size_t i = 0; i < px.size(); ++i)
    grid.rays[i] = Eigen::Vector3f(float(norm[i].x()), float(norm[i].y()), 1.0f).normalized();
  return grid.rays;
}

namespace {

void add_noise(cv::Mat& img, double sigma, unsigned seed) {
  if (sigma <= 0) return;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  for (int y = 0; y < img.rows; ++y) {
    auto* row = img.ptr<float>(y);
    for (int x = 0; x < img.cols * img.channels(); ++x) row[x] += float(n(rng));
  }
}

}  // namespace

double SimScene::led_radiance(const Eigen::Vector3d& eye, const Eigen::Vector3d& dir, const RayHit& h,
                              const Eigen::Vector3d& led, const RenderSettings& s) const {
  const Eigen::Vector3d p = eye + h.t * dir.normalized();
  Eigen::Vector3d n = h.normal;
  if (n.dot(dir) > 0) n = -n;  // the pad and table are single-sided squares
  const Surface& m = surface_at(h.tag, p);
  Eigen::Vector3d l = led - p;
  const double dist = l.norm();
  l /= dist;
  double value = kAmbient * m.albedo;
  const double cos_in = n.dot(l);
  if (cos_in > 0 && !rays_.occluded(p + 1e-3 * n, l, 0.0, dist)) {
    const double falloff = (kReferenceRange * kReferenceRange) / (dist * dist);
    const Eigen::Vector3d half = (l - dir.normalized()).normalized();
    const double spec = m.specular * std::pow(std::max(0.0, n.dot(half)), m.shininess);
    value += s.led_gain * falloff * (m.albedo * cos_in + spec);
  }
  return value;
}

cv::Mat SimScene::render_gray(const CameraModel& cam, const Pose& camera_from_world,
                              const RenderSettings& s) const {
  const int ss = std::max(1, s.supersample);
  const auto& grid = ray_grid(cam, ss);
  const Pose world_from_camera = rigid_inverse(camera_from_world);
  const Eigen::Matrix3d rot = world_from_camera.topLeftCorner<3, 3>();
  const Eigen::Vector3d eye = world_from_camera.topRightCorner<3, 1>();
  const Eigen::Vector3d led = transform_point(world_from_camera, s.led_in_camera);
  cv::Mat radiance(cam.height, cam.width, CV_32F, cv::Scalar(0));
  const int w = cam.width * ss;
  tbb::parallel_for(0, cam.height, [&](int py) {
    for (int px = 0; px < cam.width; ++px) {
      double sum = 0;
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          const Eigen::Vector3d dir = rot * grid[size_t(py * ss + sy) * w + px * ss + sx].cast<double>();
          const RayHit h = rays_.intersect(eye, dir.normalized(), 0.0, 1e5);
          if (!h.hit) continue;
          sum += led_radiance(eye, dir, h, led, s);
        }
      radiance.at<float>(py, px) = float(255.0 * 0.9 * sum / (ss * ss));
    }
  });
  add_noise(radiance, s.noise_sigma, s.seed);
  cv::Mat out;
  radiance.convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

cv::Mat SimScene::render_laser(const CameraModel& cam, const Pose& camera_from_world, const LaserSettings& laser,
                               const RenderSettings& s) const {
  RenderSettings dim = s;
  dim.led_gain *= 0.35;  // the LED is dimmed while scanning so the stripe stands out
  dim.noise_sigma = 0;
  const Pose world_from_camera = rigid_inverse(camera_from_world);
  const Eigen::Matrix3d rot = world_from_camera.topLeftCorner<3, 3>();
  const Eigen::Vector3d eye = world_from_camera.topRightCorner<3, 1>();
  const Eigen::Vector3d origin_w = transform_point(world_from_camera, laser.origin_in_camera);
  const Eigen::Vector3d n_w = rot * laser.plane_in_camera.head<3>();
  const double d_w = -n_w.dot(origin_w);
  const Eigen::Vector3d led = transform_point(world_from_camera, dim.led_in_camera);
  const auto& grid = ray_grid(cam, 1);  // the stripe's profile is smooth: one ray a pixel
  // With one ray a pixel for the grey image too, both come from the same primary hit (what a
  // separate grey render would give, value for value, at a third fewer rays).
  const bool shared = std::max(1, dim.supersample) == 1;
  cv::Mat grey = shared ? cv::Mat(cam.height, cam.width, CV_8U, cv::Scalar(0)) : render_gray(cam, camera_from_world, dim);
  cv::Mat red(cam.height, cam.width, CV_32F, cv::Scalar(0));
  const double cutoff = 4.0 * laser.sheet_sigma_mm;
  tbb::parallel_for(0, cam.height, [&](int py) {
    for (int px = 0; px < cam.width; ++px) {
      const Eigen::Vector3d ray = rot * grid[size_t(py) * cam.width + px].cast<double>();
      const Eigen::Vector3d dir = ray.normalized();
      const RayHit h = rays_.intersect(eye, dir, 0.0, 1e5);
      if (!h.hit) continue;
      if (shared) grey.at<uint8_t>(py, px) = cv::saturate_cast<uint8_t>(float(255.0 * 0.9 * led_radiance(eye, ray, h, led, dim)));
      const Eigen::Vector3d p = eye + h.t * dir;
      const double off = n_w.dot(p) + d_w;  // signed distance from the light plane, mm
      if (std::abs(off) > cutoff) continue;
      Eigen::Vector3d n = h.normal;
      if (n.dot(dir) > 0) n = -n;
      Eigen::Vector3d to_laser = origin_w - p;
      const double dist = to_laser.norm();
      to_laser /= dist;
      const double cos_in = n.dot(to_laser);
      if (cos_in <= 0) continue;
      if (rays_.occluded(p + 1e-3 * n, to_laser, 0.0, dist - 1e-3)) continue;  // laser shadow
      const double profile = std::exp(-0.5 * (off / laser.sheet_sigma_mm) * (off / laser.sheet_sigma_mm));
      red.at<float>(py, px) = float(laser.gain * surface_at(h.tag, p).red_albedo * std::sqrt(cos_in) * profile);
    }
  });
  cv::Mat bgr(cam.height, cam.width, CV_8UC3);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const float g = grey.at<uint8_t>(y, x);
      const float r = red.at<float>(y, x);
      // The stripe is red; its bright core spills a little into green and blue, as on a real sensor.
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uint8_t>(g + 0.08f * r),
                                          cv::saturate_cast<uint8_t>(g + 0.08f * r),
                                          cv::saturate_cast<uint8_t>(g + r));
    }
  return bgr;
}

cv::Mat SimScene::render_mask(const CameraModel& cam, const Pose& camera_from_world) const {
  const auto& grid = ray_grid(cam, 1);
  const Pose world_from_camera = rigid_inverse(camera_from_world);
  const Eigen::Matrix3d rot = world_from_camera.topLeftCorner<3, 3>();
  const Eigen::Vector3d eye = world_from_camera.topRightCorner<3, 1>();
  cv::Mat mask(cam.height, cam.width, CV_8U, cv::Scalar(0));
  tbb::parallel_for(0, cam.height, [&](int v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d dir = (rot * grid[size_t(v) * cam.width + u].cast<double>()).normalized();
      const RayHit h = rays_.intersect(eye, dir, 0.0, 1e5);
      if (h.hit && h.tag == kObjectTag) mask.at<uint8_t>(v, u) = 255;
    }
  });
  return mask;
}

}  // namespace beamgrasp::sim
