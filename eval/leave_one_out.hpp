// Leave-one-out evaluation for data without ground truth: each view in turn is kept out, the model
// is built from the others (the laser too, when the capture has one), reprojected into the view
// kept out, and compared with that view's own silhouette. A view the model agrees with tells
// that the silhouettes and the calibration are consistent, and how much the others carved.
#pragma once

#include <optional>
#include <vector>

#include "engine/model/model_pipeline.hpp"
#include "engine/core/reprojection.hpp"

namespace beamgrasp {

struct LeaveOneOutView {
  size_t index = 0;                // into capture.views
  SilhouetteAgreement agreement;
  std::optional<SilhouetteAgreement> peer;  // the voxel-centre carve's (eval/voxel_peer.hpp), when asked
  // With keep_masks: the others' model reprojected into the view, and the silhouette it was compared
  // with (8-bit, 255 inside), for pictures of where they disagree (agreement_picture).
  cv::Mat model_mask, silhouette;
};

struct LeaveOneOut {
  std::vector<LeaveOneOutView> views;
  double median_iou = 0, min_iou = 0;
  double median_missed = 0;  // the median over the views of the share of each silhouette missed
  std::optional<double> peer_median_iou, peer_min_iou, peer_median_missed;
};

// Every view in turn, or only `only`. The compared silhouette is the view's own, as the model
// from every view segments it (confirmed holes cleared). With `peer`, each view is also compared
// with a voxel-centre carve of the other views' same silhouettes at the beam size. Throws
// PipelineError as build_model does.
LeaveOneOut leave_one_out(const Capture& capture, const ModelSettings& settings, std::optional<size_t> only = {},
                          bool peer = false, bool keep_masks = false);

// One view's agreement as a picture: grey where the model and the silhouette agree, red where the
// silhouette is not covered (missed), blue where the model lies outside it (extra), over the
// view's image darkened to a quarter (8-bit BGR, the image's size).
cv::Mat agreement_picture(const cv::Mat& image, const cv::Mat& model_mask, const cv::Mat& silhouette);

// The model from every view of `capture`, reprojected into `held_out` (a view the capture does
// not hold) and compared with `silhouette`.
SilhouetteAgreement held_out_agreement(const Capture& capture, const ModelSettings& settings, const View& held_out,
                                       const CameraModel& held_out_camera, const cv::Mat& silhouette);

}  // namespace beamgrasp
