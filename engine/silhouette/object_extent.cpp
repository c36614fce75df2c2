#include "engine/silhouette/object_extent.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "engine/core/camera.hpp"
#include "engine/core/parallel_each.hpp"

namespace beamgrasp {

namespace {

struct Sight {
  const View* view;
  const CameraModel* camera;
  const cv::Mat* mask;
};

// Whether voxel centre p lies in the silhouettes of all but `spare` views. Off an image counts
// against it whatever the capture's outside_image says: a ring of side views all see a point high
// above the object off their top edges, and keeping it would stretch the box without end.
bool in_silhouettes(const std::vector<Sight>& sights, const Eigen::Vector3d& p, int spare) {
  int failed = 0;
  for (const Sight& s : sights) {
    // Any depth in front: the views may be in a source's units, where 1 (project's default, for mm)
    // is nearer than the object.
    const auto px = project(*s.camera, s.view->camera_from_world, p, 0.0);
    bool inside = false;
    if (px) {
      const int x = int(std::lround(px->x())), y = int(std::lround(px->y()));
      inside = x >= 0 && y >= 0 && x < s.mask->cols && y < s.mask->rows && s.mask->at<uint8_t>(y, x);
    }
    if (!inside && ++failed > spare) return false;
  }
  return true;
}

}  // namespace

std::optional<ObjectExtent> object_extent(const std::vector<View>& views, const std::vector<CameraModel>& cameras,
                                          const std::vector<cv::Mat>& masks, const ObjectExtentSettings& s) {
  std::vector<Sight> sights;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  std::vector<std::pair<size_t, double>> spread_px;  // per sight: its silhouette's reach from the centroid
  for (size_t i = 0; i < views.size() && i < masks.size() && i < cameras.size(); ++i) {
    const cv::Mat& m = masks[i];
    if (m.empty() || cv::countNonZero(m) == 0) continue;
    const cv::Moments mo = cv::moments(m, true);
    const Eigen::Vector3d c(mo.m10 / mo.m00, mo.m01 / mo.m00, 1.0);
    const Pose w = rigid_inverse(views[i].camera_from_world);
    const Eigen::Vector3d o = w.topRightCorner<3, 1>(),
                          d = (w.topLeftCorner<3, 3>() * cameras[i].K.inverse() * c).normalized();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += P;
    b += P * o;
    const cv::Rect box = cv::boundingRect(m);
    double reach = 0;
    for (const cv::Point2d corner : {cv::Point2d(box.x, box.y), cv::Point2d(box.br().x, box.y),
                                     cv::Point2d(box.x, box.br().y), cv::Point2d(box.br().x, box.br().y)})
      reach = std::max(reach, std::hypot(corner.x - c.x(), corner.y - c.y()));
    spread_px.emplace_back(sights.size(), reach);
    sights.push_back({&views[i], &cameras[i], &m});
  }
  if (sights.size() < 2) return std::nullopt;
  ObjectExtent out;
  out.centre = A.ldlt().solve(b);
  out.views_used = int(sights.size());
  if (!out.centre.allFinite()) return std::nullopt;
  // The search cube's half side: the widest silhouette, as wide at the centre's distance.
  double half = 0;
  for (const auto& [k, reach] : spread_px) {
    const Sight& sg = sights[k];
    const double depth = (sg.view->camera_from_world * out.centre.homogeneous()).z();
    if (depth > 0) half = std::max(half, depth * reach / std::min(sg.camera->K(0, 0), sg.camera->K(1, 1)));
  }
  if (!(half > 0)) return std::nullopt;
  const int n = std::max(8, s.grid);
  const int spare = int(std::floor(s.spare_views * double(sights.size())));
  for (int widening = 0; widening <= s.widenings; ++widening, half *= 2) {
    const double step = 2 * half / n;
    const Eigen::Vector3d origin = out.centre - Eigen::Vector3d::Constant(half - 0.5 * step);
    std::vector<Eigen::Vector3i> lo(size_t(n), Eigen::Vector3i::Constant(n)), hi(size_t(n), Eigen::Vector3i::Constant(-1));
    std::vector<long> count(size_t(n), 0);
    for_each_index_in_parallel(size_t(n), [&](size_t a) {
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3i v(int(a), j, k);
          if (!in_silhouettes(sights, origin + step * v.cast<double>(), spare)) continue;
          lo[a] = lo[a].cwiseMin(v);
          hi[a] = hi[a].cwiseMax(v);
          ++count[a];
        }
    });
    Eigen::Vector3i l = Eigen::Vector3i::Constant(n), h = Eigen::Vector3i::Constant(-1);
    long voxels = 0;
    for (int a = 0; a < n; ++a) {
      l = l.cwiseMin(lo[size_t(a)]);
      h = h.cwiseMax(hi[size_t(a)]);
      voxels += count[size_t(a)];
    }
    if (voxels == 0) return std::nullopt;
    const bool touches = l.minCoeff() == 0 || h.maxCoeff() == n - 1;
    if (touches && widening < s.widenings) continue;
    const Eigen::Vector3d bmin = origin + step * (l.cast<double>() - Eigen::Vector3d::Constant(0.5)),
                          bmax = origin + step * (h.cast<double>() + Eigen::Vector3d::Constant(0.5));
    const Eigen::Vector3d pad = s.grow * (bmax - bmin) + Eigen::Vector3d::Constant(step);
    out.box = Workspace{bmin - pad, bmax + pad};
    out.voxels = voxels;
    return out;
  }
  return std::nullopt;
}

}  // namespace beamgrasp
