#include "engine/model_pipeline.hpp"
#include "engine/skip_field.hpp"

#include <chrono>

#include <opencv2/core.hpp>
#include <spdlog/spdlog.h>

#include "engine/errors.hpp"
#include "engine/model_mesh.hpp"

namespace beamgrasp {

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

namespace {
ModelSettings effective(const ModelSettings& settings) {
  ModelSettings s = settings;
  if (s.paper) {
    s.silhouettes.paper_fill = true;
    s.carve.single_interval = true;
    s.combine.single_interval = true;
  }
  return s;
}
}  // namespace

ModelStream::ModelStream(const Capture& capture, const ModelSettings& settings)
    : capture_(capture),
      s_(effective(settings)),
      beams_(make_beam_model(capture.workspace, s_.beam_size)),
      data_(beams_),
      silhouettes_(capture.views.size()),
      have_view_(capture.views.size(), 0),
      frame_points_(capture.laser ? capture.laser->frames.size() : 0) {}

void ModelStream::add_view(size_t i, const View& v) {
  // II.D the silhouette, then II.E carving by it.
  auto t0 = std::chrono::steady_clock::now();
  Silhouette sil = view_silhouette(v, i, s_.silhouettes);
  silhouettes_[i] = std::move(sil);
  have_view_[i] = 1;
  ms_.silhouettes += ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  const kernels::SilhouetteView sv =
      silhouette_view(capture_.camera_of(v), v.camera_from_world, silhouettes_[i].mask, capture_.outside_image);
  if (s_.carve.skip) {
    const SkipFieldImage field = make_skip_field(silhouettes_[i].mask, capture_.outside_image, sv.camera);
    const kernels::SkipField f = field.field();
    carve_view(beams_, sv, s_.carve, data_, &f);
  } else {
    carve_view(beams_, sv, s_.carve, data_);
  }
  ms_.carve += ms_since(t0);
}

void ModelStream::add_laser_frame(size_t i, const View& f) {
  // II.F the stripe of this frame, triangulated.
  const auto t0 = std::chrono::steady_clock::now();
  const Laser& laser = *capture_.laser;
  if (std::abs(laser.plane_in_camera[3]) < 1e-6)
    throw PipelineError("laser.plane_in_camera: the light plane passes through the camera centre, so every "
                        "camera ray is parallel to it; check the laser calibration");
  if (f.image.empty())
    throw PipelineError("laser.frames[" + std::to_string(i) + "] (" + f.image_file + "): image not decoded");
  frame_points_[i] = {};
  triangulate_frame(find_stripe_peaks(f.image, s_.laser), capture_.camera_of(f), laser.plane_in_camera,
                    f.camera_from_world, int(i), s_.laser.table_tolerance, frame_points_[i]);
  ms_.laser += ms_since(t0);
}

ModelResult ModelStream::finish() {
  ModelResult r{beams_, BeamData(beams_), BeamData(beams_), {}, {}, {}, {}, ms_, {}};
  for (size_t i = 0; i < have_view_.size(); ++i)
    if (!have_view_[i]) throw PipelineError("views[" + std::to_string(i) + "] never arrived");
  r.silhouettes = silhouettes_;
  for (size_t i = 0; i < r.silhouettes.size(); ++i)
    if (r.silhouettes[i].touches_border)
      r.warnings.push_back("views[" + std::to_string(i) + "]: silhouette touches the image border");
  BeamData data = data_;
  if (data.overflowed) r.warnings.push_back(std::to_string(data.overflowed) + " beam carvings skipped (too many intervals)");
  if (data.non_empty() == 0)
    throw PipelineError("the silhouettes carved the model to nothing: check the calibration (camera poses, "
                        "intrinsics) and the workspace");
  r.silhouette_only = data;
  // The laser points in frame order, whatever order the frames came in.
  for (const LaserSurface& f : frame_points_) {
    r.laser.surface.insert(r.laser.surface.end(), f.surface.begin(), f.surface.end());
    r.laser.table.insert(r.laser.table.end(), f.table.begin(), f.table.end());
  }
  if (frame_points_.empty()) r.warnings.push_back("no laser frames: the model is the silhouette model alone");

  // II.G Combination.
  auto t0 = std::chrono::steady_clock::now();
  if (!r.laser.surface.empty() || !r.laser.table.empty()) {
    if (s_.paper) cookie_cut(beams_, laser_height_map(beams_, r.laser, s_.combine.dilate), s_.combine, data);
    else laser_carve(beams_, gather_laser_evidence(capture_, r.laser), s_.laser_carve, false, data);
  }
  if (data.non_empty() == 0)
    throw PipelineError("the laser surface cut the model to nothing: check the laser plane calibration");
  r.combined = std::move(data);
  r.ms.combine = ms_since(t0);

  // The surface.
  t0 = std::chrono::steady_clock::now();
  r.mesh = extract_model_mesh(beams_, r.combined);
  r.surface_points = beam_surface_points(beams_, r.combined);
  for (const auto& p : r.laser.surface) r.surface_points.push_back(p.world);
  r.ms.mesh = ms_since(t0);
  for (const auto& w : r.warnings) spdlog::warn("{}", w);
  return r;
}

ModelResult build_model(const Capture& capture, const ModelSettings& settings) {
  // The paper's sections in order: II.D-II.E per view, II.F per frame, then II.G and the surface.
  ModelStream stream(capture, settings);
  for (size_t i = 0; i < capture.views.size(); ++i) stream.add_view(i, capture.views[i]);
  if (capture.laser)
    for (size_t i = 0; i < capture.laser->frames.size(); ++i) stream.add_laser_frame(i, capture.laser->frames[i]);
  return stream.finish();
}

}  // namespace beamgrasp
