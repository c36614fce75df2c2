#include "engine/scene/view_support.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "engine/core/reprojection.hpp"

namespace beamgrasp {

namespace {

// The pixels the mesh's bounding box projects to, widened by `margin` and clipped to the image;
// the whole image where a corner is not in front of the camera.
cv::Rect projected_box(const TriangleMesh& mesh, const CameraModel& cam, const Pose& camera_from_world, int margin) {
  const cv::Rect image(0, 0, cam.width, cam.height);
  Eigen::Vector3d lo, hi;
  if (!mesh_bounds(mesh, lo, hi)) return {};
  double u0 = 1e30, v0 = 1e30, u1 = -1e30, v1 = -1e30;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
    const auto px = project(cam, camera_from_world, p);
    if (!px) return image;
    u0 = std::min(u0, px->x()), v0 = std::min(v0, px->y()), u1 = std::max(u1, px->x()), v1 = std::max(v1, px->y());
  }
  // Corners far off the image (near the camera's plane) held to where ints still hold them.
  const double far = 1e5;
  u0 = std::clamp(u0, -far, far), v0 = std::clamp(v0, -far, far), u1 = std::clamp(u1, -far, far), v1 = std::clamp(v1, -far, far);
  // A box seen through a lens bulges past its corners' projections by a little: the margin.
  const cv::Rect box(int(std::floor(u0)) - margin, int(std::floor(v0)) - margin, int(std::ceil(u1 - u0)) + 2 * margin + 1,
                     int(std::ceil(v1 - v0)) + 2 * margin + 1);
  return box & image;
}

// The mesh's projection over the whole image: its triangles with their corners through the lens,
// filled (at 1/16 px). A facet's edges bow under the lens by a small fraction of a pixel at the
// size the scene's facets have, well within others_grown_px. nullopt where a corner is not in
// front of the camera, or lies far off the image.
std::optional<cv::Mat> filled_projection(const TriangleMesh& mesh, const kernels::ProjectionCamera& pc, cv::Size size) {
  constexpr int kShift = 4;
  std::vector<cv::Point> corner(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto px = project(pc, mesh.vertices[i]);
    // Off the image by more than a few image sizes: the fill's fixed point would overflow, so cast.
    if (!px || std::abs(px->x()) > 4.0 * size.width + 1e3 || std::abs(px->y()) > 4.0 * size.height + 1e3)
      return std::nullopt;
    corner[i] = cv::Point(int(std::lround(px->x() * (1 << kShift))), int(std::lround(px->y() * (1 << kShift))));
  }
  cv::Mat out(size, CV_8U, cv::Scalar(0));
  for (const auto& t : mesh.triangles) {
    const cv::Point tri[3] = {corner[size_t(t[0])], corner[size_t(t[1])], corner[size_t(t[2])]};
    cv::fillConvexPoly(out, tri, 3, cv::Scalar(255), cv::LINE_8, kShift);
  }
  return out;
}

}  // namespace

std::vector<ViewSupport> view_support(const std::vector<const TriangleMesh*>& objects,
                                      const std::vector<Silhouette>& silhouettes,
                                      const std::vector<std::pair<CameraModel, Pose>>& views,
                                      const ViewSupportSettings& s, const std::vector<char>& tested) {
  if (views.size() != silhouettes.size())
    throw PipelineError("view_support: " + std::to_string(views.size()) + " cameras for " +
                        std::to_string(silhouettes.size()) + " silhouettes");
  const size_t n = objects.size();
  auto is_tested = [&](size_t k) { return tested.empty() || (k < tested.size() && tested[k]); };
  std::vector<ViewSupport> out(n);
  const int grow = std::max(0, s.others_grown_px);
  const cv::Mat grow_disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * grow + 1, 2 * grow + 1));
  const cv::Mat cross = cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3));
  for (size_t v = 0; v < views.size(); ++v) {
    const auto& [cam, pose] = views[v];
    const cv::Mat& sil = silhouettes[v].mask;
    if (sil.empty() || sil.cols != cam.width || sil.rows != cam.height) continue;
    const kernels::ProjectionCamera pc = projection_camera(cam, pose);
    // Each object's box in this view; the objects drawn are the tested ones and those whose box
    // meets a tested one's (the only ones that can explain its pixels).
    std::vector<cv::Rect> box(n);
    for (size_t k = 0; k < n; ++k) box[k] = projected_box(*objects[k], cam, pose, grow + 2);
    std::vector<cv::Mat> seen(n);
    cv::Mat covering(sil.size(), CV_8U, cv::Scalar(0));
    for (size_t j = 0; j < n; ++j) {
      bool needed = false;
      for (size_t k = 0; k < n && !needed; ++k) needed = is_tested(k) && !(box[j] & box[k]).empty();
      if (!needed || box[j].empty()) continue;
      if (auto filled = filled_projection(*objects[j], pc, sil.size())) {
        seen[j] = (*filled)(box[j]).clone();
      } else {
        seen[j] = reproject_mesh(*objects[j], cam, pose, box[j]);  // a corner behind the camera: cast
      }
      cv::Mat one;
      cv::bitwise_and(seen[j], cv::Scalar(1), one);
      cv::Mat c = covering(box[j]);
      cv::add(c, one, c);
    }
    for (size_t k = 0; k < n; ++k) {
      if (!is_tested(k) || seen[k].empty()) continue;
      const long own = cv::countNonZero(seen[k]);
      if (own == 0) continue;
      // The others: pixels covered by more objects than this one alone, grown.
      cv::Mat mine, others;
      cv::bitwise_and(seen[k], cv::Scalar(1), mine);
      cv::subtract(covering(box[k]), mine, others);
      cv::compare(others, 0, others, cv::CMP_GT);
      if (grow > 0) cv::dilate(others, others, grow_disc);
      cv::Mat sole = seen[k] & sil(box[k]) & ~others;
      cv::morphologyEx(sole, sole, cv::MORPH_OPEN, cross);
      const long px = cv::countNonZero(sole);
      out[k].most_sole_px = std::max(out[k].most_sole_px, px);
      if (px >= s.min_sole_px && double(px) >= s.min_sole_share * double(own)) ++out[k].views_needing;
    }
  }
  for (size_t k = 0; k < n; ++k)
    if (!is_tested(k)) out[k].views_needing = -1;
  return out;
}

}  // namespace beamgrasp
