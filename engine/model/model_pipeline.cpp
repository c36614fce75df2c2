#include "engine/model/model_pipeline.hpp"

#include <memory>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "engine/carve/view_contour.hpp"
#include "base/error.hpp"
#include "engine/model/model_mesh.hpp"
#include "engine/core/parallel_each.hpp"
#include "engine/core/printable_text.hpp"
#include "engine/core/reprojection.hpp"
#include "engine/carve/skip_field.hpp"
#include "base/stopwatch.hpp"

namespace beamgrasp {

namespace {
ModelSettings effective(const ModelSettings& settings) {
  ModelSettings s = settings;
  if (s.paper) {
    s.carve.method = CarveMethod::Lattice;  // the paper's beam shortening: points tested, ends bisected
    s.silhouettes.paper_fill = true;
    s.carve.single_interval = true;
    s.combine.single_interval = true;
  }
  s.silhouettes.coverage = s.carve.method == CarveMethod::Contour;  // the only reader of the shares
  return s;
}
}  // namespace

ModelStream::ModelStream(const Capture& capture, const ModelSettings& settings)
    : capture_(capture),
      s_(effective(settings)),
      rim_px_(capture.laser && !capture.laser->frames.empty() ? s_.rim_tolerance_px
                                                              : s_.rim_tolerance_px_without_laser),
      beams_(make_beam_model(capture.workspace, s_.beam_size)),
      data_(beams_),
      silhouettes_(capture.views.size()),
      proven_empty_(capture.views.size()),
      have_view_(capture.views.size(), 0),
      view_poses_(capture.views.size(), {capture.camera, Pose::Identity()}),
      frame_points_(capture.laser ? capture.laser->frames.size() : 0),
      have_frame_(frame_points_.size(), 0),
      hole_candidates_(capture.views.size()),
      hole_hits_(capture.views.size(), std::vector<CandidateHits>(frame_points_.size())),
      evidence_(empty_laser_evidence(capture)),
      frame_proven_(frame_points_.size(), 0) {}

void ModelStream::prove_empty(size_t i, cv::Mat proven_empty) {
  if (i >= proven_empty_.size())
    throw PipelineError("prove_empty: view " + std::to_string(i) + " of " + std::to_string(proven_empty_.size()));
  proven_empty_[i] = std::move(proven_empty);
}

void ModelStream::add_view(size_t i, const View& v) {
  // II.D the silhouette, then II.E carving by it.
  if (have_view_[i]) proofs_.reset();  // a view again: the silhouette model changes under the proofs
  const Stopwatch t0;
  silhouettes_[i] = extract_silhouette(v, i, s_.silhouettes, proven_empty_[i]);
  have_view_[i] = 1;
  view_poses_[i] = {capture_.camera_of(v), v.camera_from_world};
  sight_candidates(i);
  ms_.silhouettes += t0.ms();
  carve_by(i, data_);
  prove_waiting_frames();
}

void ModelStream::sight_candidates(size_t i) {
  hole_candidates_[i] = label_hole_candidates(silhouettes_[i].hole_candidates, view_poses_[i].first,
                                              view_poses_[i].second, s_.holes);
  for (size_t f = 0; f < frame_points_.size(); ++f) hole_hits_[i][f] = have_frame_[f] ? hits_of(i, f) : CandidateHits{};
}

CandidateHits ModelStream::hits_of(size_t view, size_t frame) const {
  if (hole_candidates_[view].count == 0) return {};
  return hits_on_candidates(hole_candidates_[view], frame_points_[frame].table, frame_points_[frame].surface, s_.holes);
}

ViewContour ModelStream::contour_of(size_t i) const {
  return view_contour(view_poses_[i].first, view_poses_[i].second, silhouettes_[i].mask, capture_.outside_image,
                      beams_, s_.carve.min_depth, silhouettes_[i].coverage, *s_.carve.kernels, rim_px_);
}

void ModelStream::carve_by(size_t i, BeamData& data, const ViewContour* ready) {
  const Stopwatch t0;
  if (s_.carve.method == CarveMethod::Contour) {
    if (ready) carve_view_contour(beams_, *ready, s_.carve, data);
    else carve_view_contour(beams_, contour_of(i), s_.carve, data);
    ms_.carve += t0.ms();
    return;
  }
  const kernels::SilhouetteView sv =
      kernel_view(view_poses_[i].first, view_poses_[i].second, silhouettes_[i].mask, capture_.outside_image);
  if (s_.carve.skip) {
    const SkipFieldImage field = make_skip_field(silhouettes_[i].mask, capture_.outside_image, sv.camera);
    const kernels::SkipField f = field.field();
    carve_view(beams_, sv, s_.carve, data, &f);
  } else {
    carve_view(beams_, sv, s_.carve, data);
  }
  ms_.carve += t0.ms();
}

void ModelStream::add_views(const std::vector<View>& views) {
  // The silhouettes of all views on every core, then the carving in view order (itself parallel
  // over beams): the result is add_view's, view by view.
  if (views.size() != silhouettes_.size())
    throw PipelineError("add_views: " + std::to_string(views.size()) + " views given, the capture has " +
                        std::to_string(silhouettes_.size()));
  proofs_.reset();
  const Stopwatch t0;
  for_each_index_in_parallel(views.size(), [&](size_t i) {
    silhouettes_[i] = extract_silhouette(views[i], i, s_.silhouettes, proven_empty_[i]);
  });
  ms_.silhouettes += t0.ms();
  for (size_t i = 0; i < views.size(); ++i) {
    have_view_[i] = 1;
    view_poses_[i] = {capture_.camera_of(views[i]), views[i].camera_from_world};
  }
  const Stopwatch t2;
  for_each_index_in_parallel(views.size(), [&](size_t i) { sight_candidates(i); });
  ms_.silhouettes += t2.ms();
  // The contour carve's per-view preparation (boundary, lens, bins) on every core too; the beams are
  // then carved view by view, each view on every core.
  std::vector<std::unique_ptr<ViewContour>> contours(views.size());
  if (s_.carve.method == CarveMethod::Contour) {
    const Stopwatch t1;
    for_each_index_in_parallel(views.size(), [&](size_t i) { contours[i] = std::make_unique<ViewContour>(contour_of(i)); });
    ms_.carve += t1.ms();
  }
  for (size_t i = 0; i < views.size(); ++i) carve_by(i, data_, contours[i].get());
  prove_waiting_frames();
}

void ModelStream::add_laser_frame(size_t i, const View& f) {
  // II.F the stripe of this frame, triangulated.
  const Stopwatch t0;
  triangulate(i, f);
  ms_.laser += t0.ms();
  frames_arrived({int(i)});
}

void ModelStream::add_laser_frames(const std::vector<View>& frames) {
  // Every frame's stripe on every core; each frame keeps its own points, joined in frame order.
  if (frames.size() != frame_points_.size())
    throw PipelineError("add_laser_frames: " + std::to_string(frames.size()) + " frames given, the capture has " +
                        std::to_string(frame_points_.size()));
  const Stopwatch t0;
  for_each_index_in_parallel(frames.size(), [&](size_t i) { triangulate(i, frames[i]); });
  ms_.laser += t0.ms();
  std::vector<int> all(frames.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = int(i);
  frames_arrived(all);
}

void ModelStream::frames_arrived(const std::vector<int>& frames) {
  if (s_.paper) return;  // the cookie cutter reads the points at the end
  const Stopwatch t0;
  for (int f : frames) link_laser_sheets(evidence_, size_t(f));
  // A frame already proven came again: its old proofs cannot be taken back, so every frame here
  // is proven again.
  bool again = false;
  for (int f : frames) again = again || frame_proven_[size_t(f)];
  if (again) {
    proofs_.reset();
    waiting_frames_.clear();
    for (size_t f = 0; f < have_frame_.size(); ++f)
      if (have_frame_[f]) waiting_frames_.push_back(int(f));
  } else {
    waiting_frames_.insert(waiting_frames_.end(), frames.begin(), frames.end());
  }
  ms_.combine += t0.ms();
  prove_waiting_frames();
}

void ModelStream::prove_waiting_frames() {
  if (s_.paper) return;
  for (char v : have_view_)
    if (!v) return;  // the silhouette model is not final yet
  const Stopwatch t0;
  if (!proofs_) {
    proofs_ = std::make_unique<LaserProofs>(beams_, data_);
    waiting_frames_.clear();
    for (size_t f = 0; f < have_frame_.size(); ++f)
      if (have_frame_[f]) waiting_frames_.push_back(int(f));
  }
  proofs_->prove(beams_, evidence_, s_.laser_carve, waiting_frames_);
  for (int f : waiting_frames_) frame_proven_[size_t(f)] = 1;
  waiting_frames_.clear();
  ms_.combine += t0.ms();
}

void ModelStream::triangulate(size_t i, const View& f) {
  const Laser& laser = *capture_.laser;
  if (std::abs(laser.plane_in_camera[3]) < 1e-6)
    throw PipelineError("laser.plane_in_camera: the light plane passes through the camera centre, so every "
                        "camera ray is parallel to it; check the laser calibration");
  if (f.image.empty())
    throw PipelineError("laser.frames[" + std::to_string(i) + "] (" + f.image_file + "): image not decoded");
  LaserSurface points;
  const std::vector<StripePeak> peaks = find_stripe_peaks(f.image, s_.laser);
  check_frame_peaks(peaks.size(), f.image.cols, i, f.image_file);
  // The capture's whole, counted across threads (frames may arrive on several); a frame that comes
  // again counts again, which only errs towards refusing.
  if (laser_peaks_.fetch_add(std::int64_t(peaks.size())) + std::int64_t(peaks.size()) > kMaxLaserPoints)
    throw InputError("laser.frames[" + std::to_string(i) + "] (" + f.image_file + ")",
                     "the capture's frames light over " + std::to_string(kMaxLaserPoints) + " stripe peaks, the limit");
  triangulate_frame(peaks, capture_.camera_of(f), laser.plane_in_camera, f.camera_from_world, int(i),
                    s_.laser.table_tolerance, points);
  frame_points_[i] = std::move(points);
  if (!s_.paper) prepare_laser_frame(capture_, i, frame_points_[i], evidence_);
  // The views' candidate holes already here see this frame's points now (the rest see them when
  // they come): this frame's slot of each view only, so frames may arrive on several threads.
  for (size_t v = 0; v < hole_candidates_.size(); ++v)
    if (have_view_[v]) hole_hits_[v][i] = hits_of(v, i);
  have_frame_[i] = 1;
}

void ModelStream::carve_confirmed_holes(const LaserSurface& laser, BeamData& data) {
  // A candidate is confirmed where this view's line of sight to a table point is already free in
  // the laser-carved model (engine/laser/hole_evidence.hpp); then the view carves again with it cleared.
  const double step = 0.5 * beams_.beam_size;
  const LineIsFree free = [&](const Eigen::Vector3d& eye, const Eigen::Vector3d& t) {
    // From one beam above the table point (the bottom row of beams holds the table contact) up
    // to where the line leaves the workspace.
    const Eigen::Vector3d d = (eye - t).normalized();
    for (double s = beams_.beam_size; s < 2000.0; s += step) {
      const Eigen::Vector3d p = t + s * d;
      if ((p.array() < beams_.lo.array()).any() || (p.array() > beams_.hi.array()).any()) break;
      if (model_contains(beams_, data, p)) return false;
    }
    return true;
  };
  const std::vector<TableSighting> sightings = table_sightings(capture_, laser.table);
  // What each view's candidates see of the laser points was found as views and frames arrived;
  // here it is joined in frame order, `laser.table`'s order. No table point at all: nothing to judge.
  std::vector<HoleCandidateSight> sights(silhouettes_.size());
  if (!sightings.empty())
    for (size_t i = 0; i < silhouettes_.size(); ++i) {
      if (hole_candidates_[i].count == 0) continue;
      sights[i].candidates = hole_candidates_[i];
      size_t first = 0;  // the frame's first table point in `laser.table`
      for (size_t f = 0; f < frame_points_.size(); ++f) {
        add_hits(sights[i], hole_hits_[i][f], sightings.data() + first);
        first += frame_points_[f].table.size();
      }
    }
  // A hole carved opens lines of sight for the other views: repeat until nothing more is confirmed.
  std::vector<char> done(silhouettes_.size(), 0);
  for (bool more = true; more;) {
    more = false;
    for (size_t i = 0; i < silhouettes_.size(); ++i) {
      Silhouette& sil = silhouettes_[i];
      if (done[i] || sil.hole_candidates.empty()) continue;
      const ConfirmedHoles holes = confirm_holes(sights[i], free, s_.holes);
      spdlog::debug("views[{}]: {} candidate holes, {} table points in them, {} of {} lines of sight proven empty: {} "
                    "confirmed ({} weakly)",
                    i, holes.candidates, holes.table_points, holes.lines_free, holes.lines_tested, holes.confirmed,
                    holes.confirmed_weakly);
      if (holes.confirmed == 0) continue;
      sil.mask = sil.mask & ~holes.mask;
      sil.holes_kept = holes.confirmed;
      carve_by(i, data);
      done[i] = 1;
      more = true;
    }
  }
}

void ModelStream::check_all_arrived() const {
  for (size_t i = 0; i < have_view_.size(); ++i)
    if (!have_view_[i]) throw PipelineError("views[" + std::to_string(i) + "] never arrived");
  for (size_t i = 0; i < have_frame_.size(); ++i)
    if (!have_frame_[i])
      throw PipelineError("laser.frames[" + std::to_string(i) + "] never arrived (a model without the laser is not "
                          "what the capture describes)");
}

ModelResult ModelStream::finish() & {
  check_all_arrived();
  return finish_from(data_);
}

ModelResult ModelStream::finish() && {
  check_all_arrived();
  return finish_from(std::move(data_));
}

ModelResult ModelStream::finish_from(BeamData silhouette_only) {
  // The silhouette model is kept compacted (room only for the most intervals a beam holds); the
  // combined one is the stream's own data, carved in place, then compacted too. So one full copy
  // of the beam data at the peak (118 MB at 0.25 mm) where there were two. The braces initialise
  // in order: the compacted copy first, then the move.
  ModelResult r{beams_, silhouette_only.compacted(), std::move(silhouette_only), {}, {}, {}, {}, ms_, {}, std::nullopt};
  for (size_t i = 0; i < silhouettes_.size(); ++i)
    if (silhouettes_[i].touches_border)
      r.warnings.push_back("views[" + std::to_string(i) + "]: silhouette touches the image border");
  BeamData& data = r.combined;
  if (data.overflowed) r.warnings.push_back(std::to_string(data.overflowed) + " beam carvings skipped (too many intervals)");
  if (data.non_empty() == 0)
    throw PipelineError("the silhouettes carved the model to nothing: check the calibration (camera poses, "
                        "intrinsics) and the workspace");
  // The laser points in frame order, whatever order the frames came in.
  size_t dark_frames = 0;
  for (const LaserSurface& f : frame_points_) {
    r.laser.surface.insert(r.laser.surface.end(), f.surface.begin(), f.surface.end());
    r.laser.table.insert(r.laser.table.end(), f.table.begin(), f.table.end());
    dark_frames += f.surface.empty() && f.table.empty();
  }
  if (frame_points_.empty()) r.warnings.push_back("no laser frames: the model is the silhouette model alone");
  else if (dark_frames > 0)
    r.warnings.push_back(std::to_string(dark_frames) + " of " + std::to_string(frame_points_.size()) +
                         " laser frames show no laser line in the workspace (is the laser on, the plane right?)");

  // II.G Combination (in full mode, the frames' proofs were tested as they came).
  Stopwatch t0;
  if (!r.laser.surface.empty() || !r.laser.table.empty()) {
    if (s_.paper) {
      cookie_cut(beams_, laser_height_map(beams_, r.laser, s_.combine.dilate), s_.combine, data);
    } else {
      prove_waiting_frames();
      index_laser_cells(evidence_);
      proofs_->carve(beams_, evidence_, s_.laser_carve, data);
    }
  }
  carve_confirmed_holes(r.laser, data);
  if (data.non_empty() == 0)
    throw PipelineError("the laser surface cut the model to nothing: check the laser plane calibration");
  r.combined = r.combined.compacted();
  r.ms.combine += t0.ms();
  r.silhouettes = silhouettes_;  // with the confirmed holes cleared
  r.view_poses = view_poses_;

  // The surface.
  t0 = Stopwatch();
  std::vector<kernels::SilhouetteView> carved_from;
  // Without laser frames (every real photograph set) the silhouettes are the only evidence of
  // the surface, and a rim bevelled between beam rows loses what every view sees: on the Oxford
  // dinosaur's held-out view 3 it missed 6.3% of the silhouette, on them 2.5%.
  const bool on_silhouettes = s_.silhouette_vertices || (s_.silhouette_vertices_without_laser && frame_points_.empty());
  // The contour carve moved each boundary rim_px_ out, by grown masks beyond half a pixel: the
  // vertices go where it stopped. The lattice carve tests the masks as they are.
  const GrownRim rim = grown_rim(s_.carve.method == CarveMethod::Contour ? rim_px_ : 0.0);
  std::vector<cv::Mat> grown_masks(on_silhouettes ? silhouettes_.size() : 0);
  for (size_t i = 0; i < grown_masks.size(); ++i) {
    grown_masks[i] = grow_mask(silhouettes_[i].mask, rim.grown_px);
    carved_from.push_back(kernel_view(view_poses_[i].first, view_poses_[i].second, grown_masks[i],
                                      capture_.outside_image));
  }
  r.mesh = extract_model_mesh(beams_, r.combined, carved_from, rim.remainder_px);
  r.surface_points = beam_surface_points(beams_, r.combined);
  for (const auto& p : r.laser.surface) r.surface_points.push_back(p.world);
  r.ms.mesh = t0.ms();
  for (const auto& w : r.warnings) spdlog::warn("{}", printable(w));
  return r;
}

std::vector<kernels::SilhouetteView> kernel_views(const Capture& capture, const std::vector<Silhouette>& silhouettes) {
  std::vector<kernels::SilhouetteView> views;
  for (size_t i = 0; i < silhouettes.size() && i < capture.views.size(); ++i)
    views.push_back(kernel_view(capture.camera_of(capture.views[i]), capture.views[i].camera_from_world,
                                    silhouettes[i].mask, capture.outside_image));
  return views;
}

std::optional<ViewRegistration> register_capture(Capture& capture, const ModelSettings& settings) {
  if (!settings.registration.enabled) return std::nullopt;
  ModelSettings s = effective(settings);
  s.silhouettes.coverage = true;  // the registration's carve is the contour carve
  const std::vector<Silhouette> silhouettes = extract_silhouettes(capture, s.silhouettes);
  const BeamModel beams = make_beam_model(capture.workspace, s.beam_size);
  const ViewRegistration r = register_views(capture, silhouettes, beams, s.carve, s.registration);
  apply_registration(capture, r);
  return r;
}

ModelResult build_model(const Capture& capture, const ModelSettings& settings) {
  if (settings.registration.enabled) {
    Capture registered = capture;  // the images are shared, not copied
    const std::optional<ViewRegistration> r = register_capture(registered, settings);
    ModelSettings s = settings;
    s.registration.enabled = false;
    if (r && !r->accepted && settings.registration.refused_margin_px >= 0)
      s.silhouettes.margin_px = settings.registration.refused_margin_px;
    ModelResult out = build_model(registered, s);
    out.registration = r;
    return out;
  }
  // The paper's sections in order: II.D-II.E per view, II.F per frame, then II.G and the surface.
  ModelStream stream(capture, first_round_settings(settings));
  stream.add_views(capture.views);
  if (capture.laser) stream.add_laser_frames(capture.laser->frames);
  return segment_again_by_colour(capture, std::move(stream).finish(), settings, [&](ModelStream& again) {
    again.add_views(capture.views);
    if (capture.laser) again.add_laser_frames(capture.laser->frames);
  });
}

ModelSettings first_round_settings(const ModelSettings& settings) {
  // Where rounds of multi-view segmentation may follow, the first takes the colour classification
  // as it is: its silhouettes only have to place the model that proves pixels empty (grown by the
  // discretisation before it does), and GrabCut, most of a colour view's cost, settles the
  // boundaries in the round that has that evidence.
  ModelSettings s = settings;
  if (settings.colour_rounds > 0 && !settings.paper) s.silhouettes.colour.grabcut_iterations = 0;
  return s;
}

ModelResult segment_again_by_colour(const Capture& capture, ModelResult out, const ModelSettings& settings,
                                    const std::function<void(ModelStream&)>& feed) {
  std::vector<SegmentationRound> rounds;
  for (int round = 0; round < settings.colour_rounds && !settings.paper; ++round) {
    SegmentationRound r = proofs_of_emptiness(capture, out, settings);
    if (r.proven_empty.empty()) break;
    ModelStream again(capture, round + 1 < settings.colour_rounds ? first_round_settings(settings) : settings);
    for (size_t i = 0; i < r.proven_empty.size(); ++i)
      if (!r.proven_empty[i].empty()) again.prove_empty(i, r.proven_empty[i]);
    feed(again);
    const ModelTimings before = out.ms;
    out = std::move(again).finish();
    out.ms.silhouettes += before.silhouettes;
    out.ms.carve += before.carve;
    out.ms.laser += before.laser;
    out.ms.combine += before.combine;
    out.ms.mesh += before.mesh;
    rounds.push_back(std::move(r));
  }
  out.rounds = std::move(rounds);
  clear_dark_excess(capture, out, settings);
  return out;
}

cv::Mat proven_empty_in_view(const Capture& capture, const ModelResult& model, size_t i, const ModelSettings& s,
                             double beams) {
  const View& v = capture.views[i];
  return proven_empty_in_view(capture, model, i, s, beams, reproject_mesh(model.mesh, capture.camera_of(v), v.camera_from_world));
}

cv::Mat proven_empty_in_view(const Capture& capture, const ModelResult& model, size_t i, const ModelSettings& s,
                             double beams, const cv::Mat& seen) {
  const View& v = capture.views[i];
  const CameraModel& cam = capture.camera_of(v);
  // The model's discretisation in this view: `beams` beams at the workspace's centre, in pixels.
  const Eigen::Vector3d centre = 0.5 * (capture.workspace.min + capture.workspace.max);
  const double depth = std::max(1e-6, (v.camera_from_world * centre.homogeneous()).z());
  const int grow = int(std::ceil(beams * s.beam_size * std::max(cam.K(0, 0), cam.K(1, 1)) / depth + s.proof_margin_px));
  cv::Mat reach;
  cv::dilate(seen, reach, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * grow + 1, 2 * grow + 1)));
  const cv::Mat& mask = model.silhouettes[i].mask;
  const int area = std::max(1, cv::countNonZero(mask));
  if (double(cv::countNonZero(mask & reach)) / area < s.min_proof_agreement) return {};
  return ~reach;
}

void clear_dark_excess(const Capture& capture, ModelResult& model, const ModelSettings& s) {
  model.dark_excess = {};
  if (!s.clear_dark_excess || s.paper || model.mesh.triangles.empty()) return;
  if (capture.laser && !capture.laser->frames.empty()) return;
  const size_t n = std::min(capture.views.size(), model.silhouettes.size());
  SegmentationRound cleared;
  cleared.before.resize(n);
  cleared.proven_empty.resize(n);
  for_each_index_in_parallel(n, [&](size_t i) {
    Silhouette& sil = model.silhouettes[i];
    if (sil.from_capture || sil.by_colour) return;
    // Proven empty beyond the model's discretisation (1.5 beams, as the rounds' proofs), and
    // beyond the margin alone: a region dark in the first is followed through the second up to
    // the model, where the surface between beam rows may bevel inside the silhouettes.
    const View& v = capture.views[i];
    const cv::Mat reprojected = reproject_mesh(model.mesh, capture.camera_of(v), v.camera_from_world);
    const cv::Mat far = proven_empty_in_view(capture, model, i, s, 1.5, reprojected);
    if (far.empty() || cv::countNonZero(sil.mask & far) == 0) return;
    const cv::Mat near = proven_empty_in_view(capture, model, i, s, 0.0, reprojected);
    cv::Mat grey;
    if (v.image.channels() == 1) grey = v.image;
    else cv::cvtColor(v.image, grey, v.image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    if (grey.depth() != CV_8U || grey.size() != sil.mask.size()) return;
    const cv::Mat seen = reprojected & sil.mask;
    const auto median_under = [&](const cv::Mat& where) {
      int histogram[256] = {0};
      int total = 0;
      for (int y = 0; y < grey.rows; ++y) {
        const std::uint8_t* g = grey.ptr<std::uint8_t>(y);
        const std::uint8_t* w = where.ptr<std::uint8_t>(y);
        for (int x = 0; x < grey.cols; ++x)
          if (w[x]) ++histogram[g[x]], ++total;
      }
      for (int level = 0, below = 0; level < 256; ++level)
        if ((below += histogram[level]) * 2 >= total && total > 0) return level;
      return -1;
    };
    const int pad = median_under(~sil.mask), object = median_under(seen);
    if (pad < 0 || object < 0 || object <= pad) return;  // an object no brighter than its pad: nothing to tell
    // Closer to the pad than to the object.
    const cv::Mat dark = sil.mask & near & (grey < 0.5 * (pad + object));
    // The dark regions near the model that reach a dark pixel beyond its discretisation.
    cv::Mat labels;
    const int regions = cv::connectedComponents(dark, labels, 8, CV_32S);
    std::vector<std::uint8_t> seeded(size_t(std::max(regions, 1)), 0);
    for (int y = 0; y < labels.rows; ++y) {
      const int* l = labels.ptr<int>(y);
      const std::uint8_t* f = far.ptr<std::uint8_t>(y);
      for (int x = 0; x < labels.cols; ++x)
        if (l[x] > 0 && f[x]) seeded[size_t(l[x])] = 1;
    }
    cv::Mat clear = cv::Mat::zeros(dark.size(), CV_8U);
    for (int y = 0; y < labels.rows; ++y) {
      const int* l = labels.ptr<int>(y);
      std::uint8_t* c = clear.ptr<std::uint8_t>(y);
      for (int x = 0; x < labels.cols; ++x) c[x] = l[x] > 0 && seeded[size_t(l[x])] ? 255 : 0;
    }
    if (cv::countNonZero(clear) == 0) return;
    cleared.before[i] = sil.mask.clone();
    cleared.proven_empty[i] = near;
    sil.mask.setTo(0, clear);
    if (!sil.coverage.empty()) sil.coverage.setTo(0.0f, clear);
  });
  model.dark_excess = std::move(cleared);
}

SegmentationRound proofs_of_emptiness(const Capture& capture, const ModelResult& model, const ModelSettings& s) {
  SegmentationRound r;
  if (s.colour_rounds <= 0 || model.mesh.triangles.empty()) return r;
  // The pad's views are checked against the others only where the silhouettes are all the
  // evidence (no laser frames: a real photograph set); on the rig the check would cost every
  // model a reprojection per view for what the laser already settles.
  const bool check_pad_views = !capture.laser || capture.laser->frames.empty();
  bool any = false;
  for (const Silhouette& sil : model.silhouettes) any = any || sil.by_colour || (check_pad_views && !sil.from_capture);
  if (!any) return r;
  r.before.resize(capture.views.size());
  r.proven_empty.resize(capture.views.size());
  for_each_index_in_parallel(capture.views.size(), [&](size_t i) {
    const Silhouette& sil = model.silhouettes[i];
    if (sil.from_capture || (!sil.by_colour && !check_pad_views)) return;
    const cv::Mat proven = proven_empty_in_view(capture, model, i, s, 1.5);
    if (proven.empty()) return;
    const cv::Mat& mask = sil.mask;
    const int area = std::max(1, cv::countNonZero(mask));
    if (!sil.by_colour) {
      // A pad view fails its own check when a solid region of its silhouette (one an opening of
      // pad_excess_open_px leaves: not a thin part the others missed) lies outside the others'
      // carve: a cloth fold or a stain the pad's grey cannot tell from the object. Only then is it
      // segmented again, by colour, with the proofs.
      cv::Mat excess = mask & proven;
      const int open = std::max(1, s.pad_excess_open_px);
      cv::morphologyEx(excess, excess, cv::MORPH_OPEN,
                       cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * open + 1, 2 * open + 1)));
      if (double(cv::countNonZero(excess)) < s.max_pad_excess_share * area) return;
    }
    r.before[i] = mask;
    r.proven_empty[i] = proven;
  });
  for (const cv::Mat& m : r.proven_empty)
    if (!m.empty()) return r;
  // No view had proofs: a round would segment the colour views again as they are, GrabCut aside.
  for (const Silhouette& sil : model.silhouettes)
    if (sil.by_colour) return r;
  return SegmentationRound{};
}

void register_views_in(ModelSettings& s, RegisterViews mode) {
  if (mode == RegisterViews::Off) return;
  s.registration.enabled = true;
  if (mode == RegisterViews::Auto) {
    s.registration.min_incoherence_px = kAutoRegistrationPx;
    s.registration.refused_margin_px = s.silhouettes.margin_px;
  }
  s.silhouettes.margin_px = 0;
}

}  // namespace beamgrasp
