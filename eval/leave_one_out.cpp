#include "eval/leave_one_out.hpp"

#include <algorithm>

#include "base/error.hpp"

namespace beamgrasp {

LeaveOneOut leave_one_out(const Capture& capture, const ModelSettings& settings, std::optional<size_t> only) {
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
    out.views.push_back({k, compare_masks(model, all.silhouettes[k].mask)});
  }
  std::vector<double> iou;
  for (const auto& v : out.views) iou.push_back(v.agreement.iou);
  std::sort(iou.begin(), iou.end());
  const size_t n = iou.size();
  out.median_iou = n % 2 ? iou[n / 2] : 0.5 * (iou[n / 2 - 1] + iou[n / 2]);
  out.min_iou = iou.front();
  return out;
}

SilhouetteAgreement held_out_agreement(const Capture& capture, const ModelSettings& settings, const View& held_out,
                                       const CameraModel& held_out_camera, const cv::Mat& silhouette) {
  const ModelResult r = build_model(capture, settings);
  return compare_masks(reproject_mesh(r.mesh, held_out_camera, held_out.camera_from_world), silhouette);
}

}  // namespace beamgrasp
