#include "engine/centering.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/errors.hpp"
#include "engine/silhouette.hpp"

namespace beamgrasp {

cv::Mat detect_edges(const cv::Mat& image, const EdgeSettings& s) {
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else grey = image;
  cv::Mat smooth, gx, gy;
  cv::blur(grey, smooth, cv::Size(s.mean_kernel, s.mean_kernel));
  // Both 3x3 Sobel derivatives in one pass: exactly cv::Sobel(smooth, g, CV_16S, 1, 0, 3) and
  // (0, 1, 3), with the same default border, for one read of the image.
  cv::spatialGradient(smooth, gx, gy, 3);
  // An edge where the gradient's magnitude, in float, exceeds 4 x threshold (the 3x3 Sobel weighs
  // a unit step by 4: back to grey levels per pixel). The gradients of an 8-bit image are integers
  // (|g| <= 1020), so the squared magnitude n = gx^2 + gy^2 is an exact integer and sqrtf(n) is
  // monotonic in it: the test is n >= n0, the least n whose float root exceeds the threshold. The
  // same edges as the float magnitude and threshold, without either float image or a root.
  const float limit = float(4.0 * s.threshold);
  int n0 = 0;
  if (std::isnan(limit)) {
    n0 = std::numeric_limits<int>::max();
  } else if (double(limit) * limit > 4.2e6) {
    n0 = std::numeric_limits<int>::max();  // beyond any gradient: 2 x 1020^2 < 4.2e6
  } else if (limit >= 0) {
    n0 = std::max(0, int(std::floor(double(limit) * limit)) - 2);
    while (!(std::sqrt(float(n0)) > limit)) ++n0;
  }
  cv::Mat edges(grey.size(), CV_8U);
  for (int y = 0; y < grey.rows; ++y) {
    const int16_t* a = gx.ptr<int16_t>(y);
    const int16_t* b = gy.ptr<int16_t>(y);
    uint8_t* e = edges.ptr<uint8_t>(y);
    // All-ones where n >= n0: written as a mask so that the compiler vectorises the row.
    for (int x = 0; x < grey.cols; ++x) e[x] = uint8_t(-int32_t(int32_t(a[x]) * a[x] + int32_t(b[x]) * b[x] >= n0));
  }
  return edges;
}

std::optional<CentreEstimate> find_object_centre(const cv::Mat& overview, const CameraModel& cam,
                                                 const Pose& camera_from_world, const EdgeSettings& s) {
  // The edges' outer boundary: edges, boundary following and fill (the silhouette step), then the
  // points of the outer contours. Inner edges (a hole, a plate's rim seen from above) would pull
  // the mean of all edge pixels towards wherever an object has more detail.
  SilhouetteSettings ss;
  ss.edges = s;
  ss.paper_fill = true;
  cv::Mat filled;
  try {
    filled = extract_silhouette(overview, ss, "overview").mask;
  } catch (const PipelineError&) {
    return std::nullopt;
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(filled, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<cv::Point> pts;
  for (const auto& c : contours) pts.insert(pts.end(), c.begin(), c.end());
  if (pts.empty()) return std::nullopt;
  std::vector<Eigen::Vector2d> px;
  px.reserve(pts.size());
  for (const auto& p : pts) px.emplace_back(p.x, p.y);
  const std::vector<Eigen::Vector2d> norm = undistort_pixels(cam, px);
  const Pose world_from_camera = rigid_inverse(camera_from_world);
  const Eigen::Matrix3d rot = world_from_camera.topLeftCorner<3, 3>();
  const Eigen::Vector3d eye = world_from_camera.topRightCorner<3, 1>();
  CentreEstimate est;
  est.min_xy = Eigen::Vector2d::Constant(1e30);
  est.max_xy = Eigen::Vector2d::Constant(-1e30);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (const auto& q : norm) {
    const Eigen::Vector3d dir = rot * Eigen::Vector3d(q.x(), q.y(), 1.0);
    if (dir.z() >= -1e-9) continue;  // a ray that never meets the table
    const double t = -eye.z() / dir.z();
    const Eigen::Vector2d p = (eye + t * dir).head<2>();
    sum += p;
    est.min_xy = est.min_xy.cwiseMin(p);
    est.max_xy = est.max_xy.cwiseMax(p);
    ++n;
  }
  if (n == 0) return std::nullopt;
  est.edge_pixels = n;
  est.centre = Eigen::Vector3d(sum.x() / n, sum.y() / n, 0.0);
  return est;
}

}  // namespace beamgrasp
