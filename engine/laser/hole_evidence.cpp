#include "engine/laser/hole_evidence.hpp"

#include <algorithm>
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

bool box_may_project_into(const kernels::ProjectionCamera& camera, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                          const cv::Rect& pixels) {
  // The corners' pinhole images (normalised), each in front of the camera by a safe depth. A box
  // in front projects to the convex hull of its corners' images.
  Eigen::Vector2d q[8];
  double r2 = 0;  // the largest squared radius over the hull: at a corner of it (r^2 is convex)
  for (int corner = 0; corner < 8; ++corner) {
    double pc[3];
    kernels::world_to_camera(camera, corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(),
                             corner & 4 ? hi.z() : lo.z(), pc);
    if (!(pc[2] > 1.0)) return true;
    q[corner] = Eigen::Vector2d(pc[0] / pc[2], pc[1] / pc[2]);
    r2 = std::max(r2, q[corner].squaredNorm());
  }
  // The lens moves a point of the hull by at most `lens` in each normalised coordinate.
  const double lens = std::sqrt(r2) * (std::abs(camera.k1) * r2 + std::abs(camera.k2) * r2 * r2 +
                                       std::abs(camera.k3) * r2 * r2 * r2) +
                      3.0 * (std::abs(camera.p1) + std::abs(camera.p2)) * r2;
  // Grown by 1%: far beyond the rounding of the bound and of the projections.
  const double reach = std::sqrt(2.0) * (1.01 * lens + 1e-9);
  if (!std::isfinite(reach) || camera.fx == 0 || camera.fy == 0) return true;
  // The pixels a rounded projection may name, a pixel wider all round, in normalised coordinates.
  const double ua = (pixels.x - 1.5 - camera.cx) / camera.fx, ub = (pixels.x + pixels.width + 0.5 - camera.cx) / camera.fx;
  const double va = (pixels.y - 1.5 - camera.cy) / camera.fy, vb = (pixels.y + pixels.height + 0.5 - camera.cy) / camera.fy;
  const Eigen::Vector2d rect[4] = {{ua, va}, {ub, va}, {ua, vb}, {ub, vb}};
  // Separated by more than `reach` along some axis (the rectangle's, or a line through two corner
  // images: every edge of the hull among them): then every point's image is farther than that.
  auto separated_along = [&](const Eigen::Vector2d& axis) {
    const double len = axis.norm();
    if (!(len > 1e-12)) return false;
    double h0 = 1e300, h1 = -1e300, r0 = 1e300, r1 = -1e300;
    for (const Eigen::Vector2d& p : q) h0 = std::min(h0, p.dot(axis)), h1 = std::max(h1, p.dot(axis));
    for (const Eigen::Vector2d& p : rect) r0 = std::min(r0, p.dot(axis)), r1 = std::max(r1, p.dot(axis));
    return std::max(r0 - h1, h0 - r1) > reach * len;
  };
  if (separated_along({1, 0}) || separated_along({0, 1})) return false;
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b) {
      const Eigen::Vector2d d = q[b] - q[a];
      if (separated_along({-d.y(), d.x()})) return false;
    }
  return true;
}

namespace {
// Whether some of the points may fall on the candidates' box (box_may_project_into their box).
bool may_fall_on(const HoleCandidates& c, const std::vector<LaserPoint>& points) {
  if (points.empty()) return false;
  Eigen::Vector3d lo = points.front().world, hi = lo;
  for (const LaserPoint& p : points) lo = lo.cwiseMin(p.world), hi = hi.cwiseMax(p.world);
  return box_may_project_into(c.camera, lo, hi, c.box);
}
}  // namespace

CandidateHits hits_on_candidates(const HoleCandidates& c, const std::vector<LaserPoint>& table,
                                 const std::vector<LaserPoint>& surface, const HoleEvidenceSettings& s) {
  CandidateHits out;
  if (c.count == 0) return out;
  // Every point projected (the specification) unless none of them can reach the box.
  if (may_fall_on(c, table))
    for (size_t k = 0; k < table.size(); ++k) {
      int u, v;
      if (!nearest_pixel(c.camera, table[k].world, c.image.width, c.image.height, u, v)) continue;
      if (const int l = c.label_at(u, v); l > 0) out.under.emplace_back(l, int(k));
    }
  out.refuting.assign(size_t(c.count) + 1, 0);
  if (s.weak_evidence && may_fall_on(c, surface))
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
