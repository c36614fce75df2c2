#include "engine/hole_evidence.hpp"

#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "kernels/camera_project.hpp"

namespace beamgrasp {

std::vector<TableSighting> table_sightings(const Capture& capture, const std::vector<LaserPoint>& table) {
  // Where each frame's light fanned out from: once per frame, not once per point.
  std::vector<std::optional<Eigen::Vector3d>> origin;
  if (capture.laser && capture.laser->origin_in_camera) {
    origin.reserve(capture.laser->frames.size());
    for (const auto& f : capture.laser->frames)
      origin.push_back(transform_point(rigid_inverse(f.camera_from_world), *capture.laser->origin_in_camera));
  }
  std::vector<TableSighting> out;
  out.reserve(table.size());
  for (const LaserPoint& p : table) {
    TableSighting t{p.world, p.camera_centre, std::nullopt};
    if (p.frame >= 0 && size_t(p.frame) < origin.size()) t.light_origin = origin[size_t(p.frame)];
    out.push_back(t);
  }
  return out;
}

namespace {

// Pixel (u, v) of the image a world point falls in, if any: the nearest pixel to its projection,
// as std::lround would round it (kernels::nearest_int, inline, on a value already known to lie
// within the image, so the rounding is exact and the cast in range).
bool nearest_pixel(const kernels::ProjectionCamera& pc, const Eigen::Vector3d& p, int cols, int rows, int& u, int& v) {
  const auto px = project(pc, p);
  if (!px) return false;
  const double x = px->x(), y = px->y();
  // lround(x) lies in [0, cols - 1] exactly when -0.5 < x < cols - 0.5 (halves away from zero).
  if (!(x > -0.5 && x < cols - 0.5 && y > -0.5 && y < rows - 0.5)) return false;
  u = int(kernels::nearest_int(x));
  v = int(kernels::nearest_int(y));
  return true;
}

}  // namespace

HoleCandidates label_hole_candidates(const cv::Mat& hole_candidates, const CameraModel& cam,
                                     const Pose& camera_from_world, const HoleEvidenceSettings& s) {
  HoleCandidates out;
  if (hole_candidates.empty()) return out;
  const cv::Rect image(0, 0, hole_candidates.cols, hole_candidates.rows);
  out.image = image.size();
  const cv::Rect tight = cv::boundingRect(hole_candidates);
  if (tight.empty()) return out;
  // The box widened by the shrinking's radius and a pixel: each box pixel's erosion then reads real
  // pixels only, as over the whole image (the numbering of the labels is the image's raster order
  // within the box, as over the whole image).
  const int m = std::max(0, s.refute_margin_px);
  out.box = (tight + cv::Size(2 * (m + 1), 2 * (m + 1)) - cv::Point(m + 1, m + 1)) & image;
  const cv::Mat candidates = hole_candidates(out.box);
  const int n = cv::connectedComponents(candidates, out.labels, 8, CV_32S);
  if (n <= 1) return out;
  out.count = n - 1;
  cv::erode(candidates, out.shrunk, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * m + 1, 2 * m + 1)));
  out.eye = rigid_inverse(camera_from_world).topRightCorner<3, 1>();
  out.camera = projection_camera(cam, camera_from_world);
  return out;
}

CandidateHits hits_on_candidates(const HoleCandidates& c, const std::vector<LaserPoint>& table,
                                 const std::vector<LaserPoint>& surface, const HoleEvidenceSettings& s) {
  CandidateHits out;
  if (c.count == 0) return out;
  for (size_t k = 0; k < table.size(); ++k) {
    int u, v;
    if (!nearest_pixel(c.camera, table[k].world, c.image.width, c.image.height, u, v)) continue;
    if (const int l = c.label_at(u, v); l > 0) out.under.emplace_back(l, int(k));
  }
  out.refuting.assign(size_t(c.count) + 1, 0);
  if (s.weak_evidence)
    for (const LaserPoint& p : surface) {
      int u, v;
      if (!nearest_pixel(c.camera, p.world, c.image.width, c.image.height, u, v) || !c.box.contains({u, v}) ||
          !c.shrunk.at<uint8_t>(v - c.box.y, u - c.box.x))
        continue;
      ++out.refuting[size_t(c.label_at(u, v))];
    }
  return out;
}

void add_hits(HoleCandidateSight& sight, const CandidateHits& hits, const TableSighting* frame_table) {
  const size_t n = size_t(sight.candidates.count) + 1;
  sight.under.resize(n);
  sight.refuting.resize(n, 0);
  for (const auto& [label, k] : hits.under) sight.under[size_t(label)].push_back(frame_table + k);
  for (size_t l = 0; l < hits.refuting.size() && l < n; ++l) sight.refuting[l] += hits.refuting[l];
}

ConfirmedHoles confirm_holes(const HoleCandidateSight& sight, const LineIsFree& line_is_free,
                             const HoleEvidenceSettings& s) {
  ConfirmedHoles out;
  const HoleCandidates& c = sight.candidates;
  if (c.count == 0 || sight.under.size() != size_t(c.count) + 1) return out;  // no candidate, or no laser point
  const int n = c.count + 1;
  out.candidates = c.count;
  for (const auto& pts : sight.under) out.table_points += int(pts.size());
  const Eigen::Vector3d& eye = c.eye;
  const double min_cos = std::cos(s.max_angle_deg * std::numbers::pi / 180.0);
  auto proven_empty = [&](const TableSighting& t) {
    const Eigen::Vector3d mine = (eye - t.point).normalized();
    if (mine.dot((t.camera_centre - t.point).normalized()) >= min_cos) return true;
    if (t.light_origin && mine.dot((*t.light_origin - t.point).normalized()) >= min_cos) return true;
    return line_is_free && line_is_free(eye, t.point);
  };
  std::vector<int> votes(size_t(n), 0);
  for (int l = 1; l < n; ++l) {
    const auto& pts = sight.under[size_t(l)];
    // At most max_tries of them, evenly spread, until min_points confirm.
    const size_t stride = std::max<size_t>(1, pts.size() / size_t(std::max(1, s.max_tries)));
    for (size_t k = 0; k < pts.size() && votes[size_t(l)] < s.min_points; k += stride) {
      ++out.lines_tested;
      if (proven_empty(*pts[k])) {
        ++votes[size_t(l)];
        ++out.lines_free;
      }
    }
  }
  std::vector<uint8_t> keep(size_t(n), 0);
  for (int l = 1; l < n; ++l) {
    const bool strong = votes[size_t(l)] >= s.min_points;
    const bool weak = s.weak_evidence && int(sight.under[size_t(l)].size()) >= s.min_points &&
                      sight.refuting[size_t(l)] <= s.max_refuting;
    if (strong || weak) {
      keep[size_t(l)] = 255;
      ++out.confirmed;
      out.confirmed_weakly += !strong;
    }
  }
  if (out.confirmed == 0) return out;
  const cv::Mat& labels = c.labels;
  out.mask = cv::Mat::zeros(c.image, CV_8U);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    auto* o = out.mask.ptr<uint8_t>(y + c.box.y) + c.box.x;
    for (int x = 0; x < labels.cols; ++x) o[x] = keep[size_t(l[x])];
  }
  return out;
}

}  // namespace beamgrasp
