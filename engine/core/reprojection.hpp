// The model seen again from a view, and how well two silhouettes agree: what leave-one-out and
// held-out evaluation measure on data without ground truth (a real multi-view set).
#pragma once

#include <opencv2/core.hpp>

#include "engine/core/camera.hpp"
#include "engine/core/mesh.hpp"
#include "engine/core/pose.hpp"

namespace beamgrasp {

// 8-bit mask, 255 where the line of sight through the pixel centre (the lens undone) meets the
// closed mesh: the model's silhouette in that view (Embree ray casting).
cv::Mat reproject_mesh(const TriangleMesh& mesh, const CameraModel& cam, const Pose& camera_from_world);
// The same over the pixels of `roi` only (clipped to the image): a mask of roi's size.
cv::Mat reproject_mesh(const TriangleMesh& mesh, const CameraModel& cam, const Pose& camera_from_world, cv::Rect roi);

struct SilhouetteAgreement {
  double iou = 0;       // |model and silhouette| / |model or silhouette|
  double missed = 0;    // silhouette pixels the model lacks, over the silhouette's pixels
  double extra = 0;     // model pixels outside the silhouette, over the silhouette's pixels
  long model_px = 0, silhouette_px = 0;
};

SilhouetteAgreement compare_masks(const cv::Mat& model, const cv::Mat& silhouette);

}  // namespace beamgrasp
