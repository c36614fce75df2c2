#include "engine/silhouette/centering.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "engine/silhouette/silhouette.hpp"

namespace beamgrasp {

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
