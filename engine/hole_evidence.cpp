#include "engine/hole_evidence.hpp"

#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

namespace beamgrasp {

std::vector<TableSighting> table_sightings(const Capture& capture, const std::vector<LaserPoint>& table) {
  std::vector<TableSighting> out;
  out.reserve(table.size());
  for (const LaserPoint& p : table) {
    TableSighting t{p.world, p.camera_centre, std::nullopt};
    if (capture.laser && capture.laser->origin_in_camera && p.frame >= 0 && size_t(p.frame) < capture.laser->frames.size())
      t.light_origin = transform_point(rigid_inverse(capture.laser->frames[size_t(p.frame)].camera_from_world),
                                       *capture.laser->origin_in_camera);
    out.push_back(t);
  }
  return out;
}

ConfirmedHoles confirm_holes(const cv::Mat& hole_candidates, const CameraModel& cam, const Pose& camera_from_world,
                             const std::vector<TableSighting>& table, const std::vector<LaserPoint>& surface,
                             const LineIsFree& line_is_free, const HoleEvidenceSettings& s) {
  ConfirmedHoles out;
  if (hole_candidates.empty() || table.empty()) return out;
  cv::Mat labels;
  const int n = cv::connectedComponents(hole_candidates, labels, 8, CV_32S);
  if (n <= 1) return out;
  out.candidates = n - 1;
  const Eigen::Vector3d eye = rigid_inverse(camera_from_world).topRightCorner<3, 1>();
  // The table points each candidate's pixels see (ignoring the object), in table order.
  std::vector<std::vector<const TableSighting*>> under(static_cast<size_t>(n));
  for (const TableSighting& p : table) {
    const auto px = project(cam, camera_from_world, p.point);
    if (!px) continue;
    const long u = std::lround(px->x()), v = std::lround(px->y());
    if (u < 0 || v < 0 || u >= labels.cols || v >= labels.rows) continue;
    const int l = labels.at<int>(int(v), int(u));
    if (l > 0) {
      under[size_t(l)].push_back(&p);
      ++out.table_points;
    }
  }
  const double min_cos = std::cos(s.max_angle_deg * std::numbers::pi / 180.0);
  auto proven_empty = [&](const TableSighting& t) {
    const Eigen::Vector3d mine = (eye - t.point).normalized();
    if (mine.dot((t.camera_centre - t.point).normalized()) >= min_cos) return true;
    if (t.light_origin && mine.dot((*t.light_origin - t.point).normalized()) >= min_cos) return true;
    return line_is_free && line_is_free(eye, t.point);
  };
  std::vector<int> votes(size_t(n), 0);
  for (int l = 1; l < n; ++l) {
    const auto& pts = under[size_t(l)];
    // At most max_tries of them, evenly spread, until min_points confirm.
    const size_t stride = std::max<size_t>(1, pts.size() / size_t(std::max(1, s.max_tries)));
    for (size_t k = 0; k < pts.size() && votes[size_t(l)] < s.min_points; k += stride)
    {
      ++out.lines_tested;
      if (proven_empty(*pts[k])) {
        ++votes[size_t(l)];
        ++out.lines_free;
      }
    }
  }
  // The weak class: lit surface points inside each candidate (shrunk).
  std::vector<int> refuting(size_t(n), 0);
  if (s.weak_evidence) {
    cv::Mat shrunk;
    const int m = std::max(0, s.refute_margin_px);
    cv::erode(hole_candidates, shrunk, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * m + 1, 2 * m + 1)));
    for (const LaserPoint& p : surface) {
      const auto px = project(cam, camera_from_world, p.world);
      if (!px) continue;
      const long u = std::lround(px->x()), v = std::lround(px->y());
      if (u < 0 || v < 0 || u >= labels.cols || v >= labels.rows || !shrunk.at<uint8_t>(int(v), int(u))) continue;
      ++refuting[size_t(labels.at<int>(int(v), int(u)))];
    }
  }
  std::vector<uint8_t> keep(size_t(n), 0);
  for (int l = 1; l < n; ++l) {
    const bool strong = votes[size_t(l)] >= s.min_points;
    const bool weak = s.weak_evidence && int(under[size_t(l)].size()) >= s.min_points && refuting[size_t(l)] <= s.max_refuting;
    if (strong || weak) {
      keep[size_t(l)] = 255;
      ++out.confirmed;
      out.confirmed_weakly += !strong;
    }
  }
  if (out.confirmed == 0) return out;
  out.mask = cv::Mat(labels.size(), CV_8U);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    auto* o = out.mask.ptr<uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) o[x] = keep[size_t(l[x])];
  }
  return out;
}

}  // namespace beamgrasp
