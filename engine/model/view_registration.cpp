#include "engine/model/view_registration.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include "engine/carve/view_contour.hpp"
#include "engine/model/model_mesh.hpp"
#include "engine/core/reprojection.hpp"
#include "base/stopwatch.hpp"

namespace beamgrasp {

namespace {

// The views' boundaries, extracted once, carved from any poses (the contour carve: its ends move
// continuously with the pose).
class Views {
 public:
  Views(const Capture& c, const std::vector<Silhouette>& sil, const BeamModel& m, const CarveSettings& carve)
      : capture_(c), beams_(m), carve_(carve) {
    carve_.method = CarveMethod::Contour;
    carve_.single_interval = false;
    boundary_.resize(c.views.size());
    tbb::parallel_for(size_t(0), c.views.size(), [&](size_t i) {
      boundary_[i] = view_boundary(c.camera_of(c.views[i]), sil[i].mask, c.outside_image, sil[i].coverage);
    });
  }
  size_t size() const { return boundary_.size(); }
  // `d` carved by view i seen from camera_from_world.
  void carve_one(size_t i, const Pose& camera_from_world, BeamData& d) const {
    const ViewContour vc =
        view_contour(capture_.camera_of(capture_.views[i]), camera_from_world, boundary_[i], beams_, carve_.min_depth);
    carve_view_contour(beams_, vc, carve_, d);
  }
  // Every view but `except` (none when except >= size()) carved from `poses`.
  BeamData carve_all_but(const std::vector<Pose>& poses, size_t except) const {
    BeamData d(beams_);
    for (size_t i = 0; i < size(); ++i)
      if (i != except) carve_one(i, poses[i], d);
    return d;
  }
  // The volume (mm^3) of the beams' intervals: each stack fills the model once, so half their sum.
  double volume(const BeamData& d) const {
    double length = 0;
    for (int b = 0; b < beams_.beam_count(); ++b) {
      const double* iv = d.of(b);
      for (int k = 0; k < d.count[b]; ++k) length += iv[2 * k + 1] - iv[2 * k];
    }
    return 0.5 * length * beams_.beam_size * beams_.beam_size;
  }

 private:
  const Capture& capture_;
  const BeamModel& beams_;
  CarveSettings carve_;
  std::vector<BoundarySegments> boundary_;
};

// The centres of the mask's boundary pixels, less those on the image's edge (where the object may
// be cut off, not bounded).
std::vector<cv::Point2f> boundary_pixels(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  std::vector<cv::Point2f> out;
  for (const auto& c : contours)
    for (const cv::Point& p : c)
      if (p.x > 0 && p.y > 0 && p.x < mask.cols - 1 && p.y < mask.rows - 1) out.emplace_back(float(p.x), float(p.y));
  return out;
}

// Pattern search for the shift maximising f within [-range, range]^2: from `start`, the best of
// the 8 neighbours `step` away while one gains min_gain of the value, then half the step.
template <class F>
Eigen::Vector2d climb(F f, Eigen::Vector2d start, double range, double step, double finest, double min_gain,
                      double& best) {
  Eigen::Vector2d at = start;
  best = f(at);
  for (; step >= finest - 1e-12; step /= 2) {
    for (int moves = 0; moves < 16; ++moves) {
      Eigen::Vector2d next = at;
      double next_value = best;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          if (dx == 0 && dy == 0) continue;
          const Eigen::Vector2d p = at + step * Eigen::Vector2d(dx, dy);
          if (std::abs(p.x()) > range + 1e-9 || std::abs(p.y()) > range + 1e-9) continue;
          const double v = f(p);
          if (v > next_value) {
            next = p;
            next_value = v;
          }
        }
      if (!(next_value > best * (1 + min_gain) + 1e-9)) break;
      at = next;
      best = next_value;
    }
  }
  return at;
}

}  // namespace

Pose shifted_in_camera(const Pose& camera_from_world, const Eigen::Vector2d& shift_mm) {
  Pose p = camera_from_world;
  p(0, 3) += shift_mm.x();
  p(1, 3) += shift_mm.y();
  return p;
}

namespace {

std::vector<Pose> shifted_poses(const Capture& capture, const Eigen::Vector2d& common,
                                const std::vector<Eigen::Vector2d>& own) {
  std::vector<Pose> p(capture.views.size());
  for (size_t i = 0; i < p.size(); ++i) p[i] = shifted_in_camera(capture.views[i].camera_from_world, common + own[i]);
  return p;
}

// How far (RMS px) each view's silhouette boundary stands outside the hull the others carve, seen
// from it: 0 for views that agree and exact masks. Mean over the views.
double incoherence(const Capture& capture, const Views& views, const BeamModel& beams,
                   const std::vector<std::vector<cv::Point2f>>& edge, const std::vector<Pose>& poses,
                   const RegistrationSettings& s) {
  double sum = 0;
  int counted = 0;
  for (size_t k = 0; k < edge.size(); ++k) {
    if (edge[k].empty()) continue;
    const CameraModel& cam = capture.camera_of(capture.views[k]);
    const TriangleMesh hull = extract_model_mesh(beams, views.carve_all_but(poses, k));
    cv::Rect roi = cv::boundingRect(edge[k]);
    roi = cv::Rect(roi.x - 2, roi.y - 2, roi.width + 4, roi.height + 4) & cv::Rect(0, 0, cam.width, cam.height);
    const cv::Mat seen = reproject_mesh(hull, cam, poses[k], roi);
    double outside = 0;
    if (cv::countNonZero(seen) == 0) {
      outside = s.max_shift_px;  // the others carved all of it away: as far out as a shift may go
    } else {
      cv::Mat distance;
      cv::distanceTransform(seen == 0, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      double sq = 0;
      for (const cv::Point2f& p : edge[k]) {
        const double d = std::min<double>(distance.at<float>(int(p.y) - roi.y, int(p.x) - roi.x), s.max_shift_px);
        sq += d * d;
      }
      outside = std::sqrt(sq / double(edge[k].size()));
    }
    sum += outside;
    ++counted;
  }
  return counted ? sum / counted : 0.0;
}

// Each view's own shift, against what the others carve, in passes until none moves.
std::vector<Eigen::Vector2d> own_shifts(const Capture& capture, const Views& views, const Eigen::Vector2d& common,
                                        const RegistrationSettings& s) {
  const size_t n = capture.views.size();
  std::vector<Eigen::Vector2d> own(n, Eigen::Vector2d::Zero());
  for (int pass = 0; pass < s.per_view_passes; ++pass) {
    bool moved = false;
    for (size_t i = 0; i < n; ++i) {
      const BeamData rest = views.carve_all_but(shifted_poses(capture, common, own), i);
      double v = 0;
      const Eigen::Vector2d best = climb(
          [&](const Eigen::Vector2d& t) {
            BeamData d = rest;
            views.carve_one(i, shifted_in_camera(capture.views[i].camera_from_world, common + t), d);
            return views.volume(d);
          },
          own[i], s.per_view_range_mm, s.per_view_step_mm, s.finest_step_mm, s.min_gain, v);
      moved = moved || best != own[i];
      own[i] = best;
    }
    if (!moved) break;
  }
  return own;
}

// The views' own shifts, less what is a move of the whole scene: shifts R_i w (the world moved by
// w, seen in each camera) carve the same hull wherever the object stands, so the volume cannot see
// them, but they would move the model, and the grasp, by w. The least-squares w goes. (The common
// shift is no such move: the same shift in every camera frame is not a world translation seen from
// cameras turned different ways.)
void remove_scene_move(const Capture& capture, std::vector<Eigen::Vector2d>& own) {
  Eigen::Matrix3d normal = 1e-9 * Eigen::Matrix3d::Identity();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < own.size(); ++i) {
    const Eigen::Matrix<double, 2, 3> P = capture.views[i].camera_from_world.topLeftCorner<2, 3>();
    normal += P.transpose() * P;
    rhs += P.transpose() * own[i];
  }
  const Eigen::Vector3d w = normal.ldlt().solve(rhs);
  for (size_t i = 0; i < own.size(); ++i) own[i] -= capture.views[i].camera_from_world.topLeftCorner<2, 3>() * w;
}

}  // namespace

ViewRegistration register_views(const Capture& capture, const std::vector<Silhouette>& silhouettes,
                                const BeamModel& beams, const CarveSettings& carve, const RegistrationSettings& s) {
  const Stopwatch clock;
  ViewRegistration r;
  const size_t n = capture.views.size();
  r.view_mm.assign(n, Eigen::Vector2d::Zero());
  if (n < 3) return r;  // two views leave each one nothing to be held against but the other
  const Views views(capture, silhouettes, beams, carve);
  std::vector<std::vector<cv::Point2f>> edge(n);
  tbb::parallel_for(size_t(0), n, [&](size_t i) { edge[i] = boundary_pixels(silhouettes[i].mask); });
  const std::vector<Eigen::Vector2d> none(n, Eigen::Vector2d::Zero());
  const std::vector<Pose> as_given = shifted_poses(capture, Eigen::Vector2d::Zero(), none);
  r.volume_before_mm3 = views.volume(views.carve_all_but(as_given, n));
  r.incoherence_before_px = incoherence(capture, views, beams, edge, as_given, s);
  if (r.incoherence_before_px < s.min_incoherence_px) {  // coherent enough as given: no search
    r.incoherence_after_px = r.incoherence_before_px;
    r.volume_after_mm3 = r.volume_before_mm3;
    r.ms = clock.ms();
    return r;
  }
  // 1. The common shift, by the volume the views carve together; 2. each view's own; 3. less a
  // move of the whole scene.
  double volume = 0;
  const Eigen::Vector2d common = climb(
      [&](const Eigen::Vector2d& t) { return views.volume(views.carve_all_but(shifted_poses(capture, t, none), n)); },
      Eigen::Vector2d::Zero(), s.common_range_mm, s.common_step_mm, s.finest_step_mm, s.min_gain, volume);
  std::vector<Eigen::Vector2d> own = own_shifts(capture, views, common, s);
  remove_scene_move(capture, own);
  const std::vector<Pose> registered = shifted_poses(capture, common, own);
  r.incoherence_after_px = incoherence(capture, views, beams, edge, registered, s);
  r.volume_after_mm3 = views.volume(views.carve_all_but(registered, n));
  // 4. Kept only when the views then agree better: the largest hull is not always the true one.
  r.accepted = r.incoherence_after_px < r.incoherence_before_px - s.min_coherence_gain_px &&
               r.incoherence_after_px < s.max_incoherence_ratio * r.incoherence_before_px;
  if (r.accepted) {
    r.common_mm = common;
    r.view_mm = own;
    r.laser_mm = common;  // the frames' own errors are not the views'
  }
  r.ms = clock.ms();
  return r;
}

void apply_registration(Capture& capture, const ViewRegistration& r) {
  for (size_t i = 0; i < capture.views.size(); ++i) {
    const Eigen::Vector2d own = i < r.view_mm.size() ? r.view_mm[i] : Eigen::Vector2d::Zero();
    capture.views[i].camera_from_world = shifted_in_camera(capture.views[i].camera_from_world, r.common_mm + own);
  }
  if (capture.laser)
    for (View& f : capture.laser->frames) f.camera_from_world = shifted_in_camera(f.camera_from_world, r.laser_mm);
}

}  // namespace beamgrasp
