#include "engine/model_pipeline.hpp"

#include <chrono>

#include <spdlog/spdlog.h>

#include "engine/errors.hpp"
#include "engine/model_mesh.hpp"

namespace beamgrasp {

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

ModelResult build_model(const Capture& capture, const ModelSettings& settings) {
  ModelSettings s = settings;
  if (s.paper) {
    s.silhouettes.paper_fill = true;
    s.carve.single_interval = true;
    s.combine.single_interval = true;
  }
  const BeamModel beams = make_beam_model(capture.workspace, s.beam_size);
  ModelResult r{beams, BeamData(beams), BeamData(beams), {}, {}, {}, {}, {}, {}};

  // II.D Silhouettes.
  auto t0 = std::chrono::steady_clock::now();
  r.silhouettes = extract_silhouettes(capture, s.silhouettes);
  for (size_t i = 0; i < r.silhouettes.size(); ++i)
    if (r.silhouettes[i].touches_border)
      r.warnings.push_back("views[" + std::to_string(i) + "]: silhouette touches the image border");
  r.ms.silhouettes = ms_since(t0);

  // II.E Carving, view by view.
  t0 = std::chrono::steady_clock::now();
  BeamData data(beams);
  for (size_t i = 0; i < capture.views.size(); ++i) {
    const View& v = capture.views[i];
    carve_view(beams, silhouette_view(capture.camera_of(v), v.camera_from_world, r.silhouettes[i].mask,
                                      capture.outside_image),
               s.carve, data);
  }
  if (data.overflowed) r.warnings.push_back(std::to_string(data.overflowed) + " beams needed more intervals than kept");
  if (data.non_empty() == 0)
    throw PipelineError("the silhouettes carved the model to nothing: check the calibration (camera poses, "
                        "intrinsics) and the workspace");
  r.silhouette_only = data;
  r.ms.carve = ms_since(t0);

  // II.F Laser surface.
  t0 = std::chrono::steady_clock::now();
  if (capture.laser && !capture.laser->frames.empty()) {
    r.laser = extract_laser_surface(capture, s.laser);
  } else {
    r.warnings.push_back("no laser frames: the model is the silhouette model alone");
  }
  r.ms.laser = ms_since(t0);

  // II.G Combination.
  t0 = std::chrono::steady_clock::now();
  if (!r.laser.surface.empty() || !r.laser.table.empty()) {
    if (s.paper) cookie_cut(beams, laser_height_map(beams, r.laser, s.combine.dilate), s.combine, data);
    else laser_carve(beams, gather_laser_evidence(capture, r.laser), s.laser_carve, false, data);
  }
  if (data.non_empty() == 0)
    throw PipelineError("the laser surface cut the model to nothing: check the laser plane calibration");
  r.combined = std::move(data);
  r.ms.combine = ms_since(t0);

  // The surface.
  t0 = std::chrono::steady_clock::now();
  r.mesh = extract_model_mesh(beams, r.combined);
  r.surface_points = beam_surface_points(beams, r.combined);
  for (const auto& p : r.laser.surface) r.surface_points.push_back(p.world);
  r.ms.mesh = ms_since(t0);
  for (const auto& w : r.warnings) spdlog::warn("{}", w);
  return r;
}

}  // namespace beamgrasp
