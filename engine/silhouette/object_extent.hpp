// Where the object is, from its silhouettes alone: for a multi-view set that comes with no
// workspace (an import of projection matrices, COLMAP or NeRF poses, whose units and framing are
// arbitrary). The views' common field of view is a poor stand-in: a turntable's cameras see far
// more than the object, or, zoomed in, less of it than the object's size.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/capture.hpp"

namespace beamgrasp {

struct ObjectExtentSettings {
  int grid = 64;            // voxels along the search cube's side
  double grow = 0.1;        // the box grown by this share of its size on each side (and a voxel)
  int widenings = 3;        // the search cube doubled at most this often while the hull reaches its side
  // A voxel may fall outside this share of the views' silhouettes (off the image included): a view
  // that cut the object off, or segmented it badly, does not shrink the box.
  double spare_views = 0.1;
};

struct ObjectExtent {
  Workspace box;
  Eigen::Vector3d centre;   // the point nearest every view's ray through its silhouette's centroid
  int views_used = 0;       // views with a silhouette
  long voxels = 0;          // of the coarse hull
};

// The box of a coarse voxel-centre hull of `masks` (one per view, 8-bit, empty for a view to
// skip), searched in a cube around the point nearest every view's ray through its mask's
// centroid, as wide as the widest silhouette seen from there, doubled while the hull touches it.
// nullopt when fewer than two views have a silhouette or the hull is empty.
std::optional<ObjectExtent> object_extent(const std::vector<View>& views, const std::vector<CameraModel>& cameras,
                                          const std::vector<cv::Mat>& masks, const ObjectExtentSettings& s = {});

}  // namespace beamgrasp
