// The crude method leave-one-out is measured against: a plain voxel-centre carve (a voxel is kept
// when its centre projects inside every view's silhouette, or off the image where the capture's
// outside_image is keep), reprojected as solid cubes. It shares our silhouettes and cameras and
// nothing else (no beams, no sub-pixel boundary, no laser), so `beamgrasp loo --peer` shows how
// far the beam model is ahead of it on the same data.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/capture.hpp"

namespace beamgrasp {

struct VoxelCarve {
  double voxel_mm = 2.0;
  std::vector<Eigen::Vector3d> kept;  // the kept voxels' centres, world mm
};

// Carves the workspace's voxels (side voxel_mm) with the views `use` of `capture` and their
// silhouettes `masks` (one per view of the capture, 255 inside).
VoxelCarve voxel_centre_carve(const Capture& capture, const std::vector<cv::Mat>& masks, const std::vector<size_t>& use,
                              double voxel_mm);

// The kept voxels drawn as cubes into a view: each cube's projected corners filled as their convex
// hull. A mask of the camera's size, 255 where a voxel covers the pixel.
cv::Mat reproject_voxels(const VoxelCarve& carve, const CameraModel& camera, const Pose& camera_from_world);

}  // namespace beamgrasp
