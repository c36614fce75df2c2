#include "engine/core/reprojection.hpp"

#include <algorithm>

#include <tbb/parallel_for.h>

#include "engine/core/raycast.hpp"

namespace beamgrasp {

cv::Mat reproject_mesh(const TriangleMesh& mesh, const CameraModel& cam, const Pose& camera_from_world) {
  return reproject_mesh(mesh, cam, camera_from_world, cv::Rect(0, 0, cam.width, cam.height));
}

cv::Mat reproject_mesh(const TriangleMesh& mesh, const CameraModel& cam, const Pose& camera_from_world, cv::Rect roi) {
  roi &= cv::Rect(0, 0, cam.width, cam.height);
  cv::Mat out(std::max(0, roi.height), std::max(0, roi.width), CV_8U, cv::Scalar(0));
  if (mesh.triangles.empty() || roi.area() == 0) return out;
  RayScene scene;
  scene.add_mesh(mesh, 0);
  scene.commit();
  std::vector<Eigen::Vector2d> px(size_t(roi.width) * size_t(roi.height));
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) px[size_t(v) * size_t(roi.width) + size_t(u)] = Eigen::Vector2d(roi.x + u, roi.y + v);
  const std::vector<Eigen::Vector2d> norm = undistort_pixels(cam, px);
  const Pose world_from_camera = rigid_inverse(camera_from_world);
  const Eigen::Matrix3d rot = world_from_camera.topLeftCorner<3, 3>();
  const Eigen::Vector3d eye = world_from_camera.topRightCorner<3, 1>();
  tbb::parallel_for(0, roi.height, [&](int v) {
    auto* row = out.ptr<uint8_t>(v);
    for (int u = 0; u < roi.width; ++u) {
      const Eigen::Vector2d& n = norm[size_t(v) * size_t(roi.width) + size_t(u)];
      const Eigen::Vector3d dir = (rot * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
      if (scene.occluded(eye, dir, 0.0, 1e30)) row[u] = 255;
    }
  });
  return out;
}

SilhouetteAgreement compare_masks(const cv::Mat& model, const cv::Mat& silhouette) {
  CV_Assert(model.size() == silhouette.size() && model.type() == CV_8U && silhouette.type() == CV_8U);
  SilhouetteAgreement a;
  long both = 0, either = 0, missed = 0, extra = 0;
  for (int y = 0; y < model.rows; ++y) {
    const auto* m = model.ptr<uint8_t>(y);
    const auto* s = silhouette.ptr<uint8_t>(y);
    for (int x = 0; x < model.cols; ++x) {
      const bool in_m = m[x] != 0, in_s = s[x] != 0;
      a.model_px += in_m;
      a.silhouette_px += in_s;
      both += in_m && in_s;
      either += in_m || in_s;
      missed += in_s && !in_m;
      extra += in_m && !in_s;
    }
  }
  a.iou = either ? double(both) / double(either) : 1.0;
  a.missed = a.silhouette_px ? double(missed) / double(a.silhouette_px) : 0.0;
  a.extra = a.silhouette_px ? double(extra) / double(a.silhouette_px) : 0.0;
  return a;
}

}  // namespace beamgrasp
