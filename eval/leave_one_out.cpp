#include "eval/leave_one_out.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "eval/voxel_peer.hpp"

namespace beamgrasp {

namespace {

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

LeaveOneOut leave_one_out(const Capture& capture, const ModelSettings& settings, std::optional<size_t> only,
                          bool peer, bool keep_masks) {
  if (capture.views.size() < 2) throw PipelineError("leave-one-out needs at least two views");
  if (only && *only >= capture.views.size())
    throw InputError("view " + std::to_string(*only), "the capture has " + std::to_string(capture.views.size()) + " views");
  // Each view's own silhouette, as the model from all views segments it.
  const ModelResult all = build_model(capture, settings);
  LeaveOneOut out;
  for (size_t k = 0; k < capture.views.size(); ++k) {
    if (only && k != *only) continue;
    Capture rest = capture;
    rest.views.erase(rest.views.begin() + long(k));
    const ModelResult r = build_model(rest, settings);
    const View& v = capture.views[k];
    const cv::Mat model = reproject_mesh(r.mesh, capture.camera_of(v), v.camera_from_world);
    LeaveOneOutView result{k, compare_masks(model, all.silhouettes[k].mask), std::nullopt, {}, {}};
    if (keep_masks) {
      result.model_mask = model;
      result.silhouette = all.silhouettes[k].mask;
    }
    if (peer) {
      std::vector<cv::Mat> masks;
      std::vector<size_t> use;
      for (size_t j = 0; j < capture.views.size(); ++j) {
        masks.push_back(all.silhouettes[j].mask);
        if (j != k) use.push_back(j);
      }
      const VoxelCarve voxels = voxel_centre_carve(capture, masks, use, settings.beam_size);
      result.peer = compare_masks(reproject_voxels(voxels, capture.camera_of(v), v.camera_from_world),
                                  all.silhouettes[k].mask);
    }
    out.views.push_back(result);
  }
  std::vector<double> iou, peer_iou, missed, peer_missed;
  for (const auto& v : out.views) {
    iou.push_back(v.agreement.iou);
    missed.push_back(v.agreement.missed);
    if (v.peer) {
      peer_iou.push_back(v.peer->iou);
      peer_missed.push_back(v.peer->missed);
    }
  }
  out.median_iou = median_of(iou);
  out.min_iou = *std::min_element(iou.begin(), iou.end());
  out.median_missed = median_of(missed);
  if (!peer_iou.empty()) {
    out.peer_median_iou = median_of(peer_iou);
    out.peer_min_iou = *std::min_element(peer_iou.begin(), peer_iou.end());
    out.peer_median_missed = median_of(peer_missed);
  }
  return out;
}

cv::Mat agreement_picture(const cv::Mat& image, const cv::Mat& model_mask, const cv::Mat& silhouette) {
  CV_Assert(model_mask.size() == silhouette.size() && model_mask.type() == CV_8U && silhouette.type() == CV_8U);
  cv::Mat out;
  if (image.size() == model_mask.size() && image.depth() == CV_8U) {
    if (image.channels() == 1) cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
    else if (image.channels() == 3) out = image.clone();
  }
  if (out.empty()) out = cv::Mat(model_mask.size(), CV_8UC3, cv::Scalar::all(0));
  out *= 0.25;
  for (int y = 0; y < out.rows; ++y) {
    const auto* m = model_mask.ptr<uint8_t>(y);
    const auto* s = silhouette.ptr<uint8_t>(y);
    auto* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < out.cols; ++x) {
      if (m[x] && s[x]) o[x] = cv::Vec3b(160, 160, 160);
      else if (s[x]) o[x] = cv::Vec3b(0, 0, 255);
      else if (m[x]) o[x] = cv::Vec3b(255, 64, 0);
    }
  }
  return out;
}

SilhouetteAgreement held_out_agreement(const Capture& capture, const ModelSettings& settings, const View& held_out,
                                       const CameraModel& held_out_camera, const cv::Mat& silhouette) {
  const ModelResult r = build_model(capture, settings);
  return compare_masks(reproject_mesh(r.mesh, held_out_camera, held_out.camera_from_world), silhouette);
}

}  // namespace beamgrasp
