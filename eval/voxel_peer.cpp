#include "eval/voxel_peer.hpp"

#include <opencv2/imgproc.hpp>

#include "engine/core/camera.hpp"

namespace beamgrasp {

VoxelCarve voxel_centre_carve(const Capture& capture, const std::vector<cv::Mat>& masks, const std::vector<size_t>& use,
                              double voxel_mm) {
  VoxelCarve out;
  out.voxel_mm = voxel_mm;
  const Eigen::Vector3d lo = capture.workspace.min, hi = capture.workspace.max;
  const Eigen::Vector3i n = ((hi - lo) / voxel_mm).array().ceil().cast<int>().cwiseMax(1);
  const bool keep_outside = capture.outside_image == OutsideImage::Keep;
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const Eigen::Vector3d p = lo + voxel_mm * (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5));
        bool inside = true;
        for (size_t v : use) {
          const View& view = capture.views[v];
          const auto uv = project(capture.camera_of(view), view.camera_from_world, p);
          if (!uv) {
            inside = false;  // behind the camera: the view cannot see it there, a silhouette cone has no such part
            break;
          }
          const int x = int(std::lround(uv->x())), y = int(std::lround(uv->y()));
          const cv::Mat& m = masks[v];
          if (x < 0 || y < 0 || x >= m.cols || y >= m.rows) {
            if (keep_outside) continue;
            inside = false;
            break;
          }
          if (m.at<unsigned char>(y, x) == 0) {
            inside = false;
            break;
          }
        }
        if (inside) out.kept.push_back(p);
      }
  return out;
}

cv::Mat reproject_voxels(const VoxelCarve& carve, const CameraModel& camera, const Pose& camera_from_world) {
  cv::Mat mask(camera.height, camera.width, CV_8U, cv::Scalar(0));
  const double h = 0.5 * carve.voxel_mm;
  std::vector<cv::Point> corners, hull;
  for (const Eigen::Vector3d& c : carve.kept) {
    corners.clear();
    bool seen = true;
    for (int k = 0; k < 8 && seen; ++k) {
      const Eigen::Vector3d p = c + Eigen::Vector3d(k & 1 ? h : -h, k & 2 ? h : -h, k & 4 ? h : -h);
      const auto uv = project(camera, camera_from_world, p);
      if (!uv || !uv->allFinite() || uv->cwiseAbs().maxCoeff() > 1e6) seen = false;
      else corners.emplace_back(int(std::lround(uv->x())), int(std::lround(uv->y())));
    }
    if (!seen) continue;
    cv::convexHull(corners, hull);
    cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  }
  return mask;
}

}  // namespace beamgrasp
