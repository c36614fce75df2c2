#include "app/model_outputs.hpp"

#include <algorithm>

#include "base/error.hpp"
#include "eval/evaluate.hpp"
#include "engine/model/model_mesh.hpp"
#include "engine/pipeline/plan_capture.hpp"
#include "io/capture_io.hpp"
#include "io/json_fields.hpp"
#include "io/mesh_io.hpp"
#include "kernels/dispatch.hpp"

namespace beamgrasp::app {

namespace {

ModelResult stream_views_and_frames(const std::string& capture_dir, const Capture& capture,
                                    const ModelSettings& streamed, const std::optional<ViewRegistration>& registration) {
  const auto feed = [&](ModelStream& stream) {
    for (size_t i = 0; i < capture.views.size(); ++i) stream.add_view(i, capture.views[i]);
    if (!capture.laser) return;
    // The frames decoded a batch at a time on every core (decoding is most of reading them), then
    // streamed in order: a batch's worth in memory, not the whole sweep. An undecodable frame
    // fails as it would in order, after the frames before it.
    constexpr size_t kBatch = 16;
    const size_t n = capture.laser->frames.size();
    for (size_t first = 0; first < n; first += kBatch) {
      const std::vector<View> batch = io::read_in_parallel(std::min(kBatch, n - first), [&](size_t k) {
        View frame = capture.laser->frames[first + k];
        frame.image = io::load_laser_frame(capture_dir, capture, first + k);
        return frame;
      });
      for (size_t k = 0; k < batch.size(); ++k) stream.add_laser_frame(first + k, batch[k]);
    }
  };
  ModelStream stream(capture, first_round_settings(streamed));
  feed(stream);
  ModelResult r = segment_again_by_colour(capture, std::move(stream).finish(), streamed, feed);
  r.registration = registration;
  return r;
}

}  // namespace

ModelResult stream_model_from_folder(const std::string& capture_dir, Capture& capture, const ModelSettings& s) {
  io::ReadOptions options;
  options.decode_laser_frames = false;
  capture = io::read_capture(capture_dir, options);
  // The views registered first (their images are decoded; the frames' poses move with them).
  const std::optional<ViewRegistration> registration = register_capture(capture, s);
  ModelSettings streamed = s;
  streamed.registration.enabled = false;
  // The engine names a frame by its key and file; the user needs the capture too.
  const auto in_capture = [&](const InputError& e) {
    return InputError(capture_dir + "/capture.json: " + e.where(), e.detail());
  };
  try {
    return stream_views_and_frames(capture_dir, capture, streamed, registration);
  } catch (const InputError& e) {
    if (e.where().rfind("laser.", 0) == 0 || e.where().rfind("views", 0) == 0) throw in_capture(e);
    throw;
  }
}

TriangleMesh load_truth(const std::string& capture_dir, const Capture& capture) {
  if (!capture.truth) throw InputError(capture_dir + "/capture.json: truth", "--eval needs a capture with truth");
  return transformed(io::read_mesh(std::filesystem::path(capture_dir) / capture.truth->mesh_file),
                     capture.truth->world_from_object);
}

nlohmann::json write_model_outputs(const std::filesystem::path& out, const std::string& capture_dir,
                                   const Capture& capture, const ModelResult& r, bool paper, bool eval) {
  nlohmann::json j;
  j["capture"] = capture_dir;
  j["mode"] = paper ? "paper" : "full";
  j["beam_size"] = r.beams.beam_size;
  j["beams"] = r.beams.beam_count();
  j["non_empty_beams"] = r.combined.non_empty();
  j["surface_points"] = r.surface_points.size();
  j["laser_points"] = r.laser.surface.size();
  j["volume_mm3"] = mesh_volume(r.mesh);
  j["timings_ms"] = {{"silhouettes", r.ms.silhouettes}, {"carve", r.ms.carve}, {"laser", r.ms.laser},
                     {"combine", r.ms.combine}, {"mesh", r.ms.mesh}};
  j["warnings"] = r.warnings;
  // How each view was segmented (engine/silhouette/silhouette.hpp): its ready-made mask, the black
  // pad's edges, or learnt background colours; and the rounds of multi-view segmentation.
  {
    nlohmann::json views = nlohmann::json::array();
    for (const Silhouette& s : r.silhouettes)
      views.push_back(s.from_capture ? "mask" : s.by_colour ? "colour" : "pad");
    nlohmann::json rounds = nlohmann::json::array();
    for (const SegmentationRound& round : r.rounds) {
      int proven = 0;
      for (const cv::Mat& m : round.proven_empty) proven += !m.empty();
      rounds.push_back({{"views_with_proofs", proven}});
    }
    // The pixels clear_dark_excess took from each view's silhouette (0 where it left it alone).
    nlohmann::json cleared = nlohmann::json::array();
    for (size_t i = 0; i < r.silhouettes.size(); ++i) {
      const bool did = i < r.dark_excess.before.size() && !r.dark_excess.before[i].empty();
      cleared.push_back(did ? cv::countNonZero(r.dark_excess.before[i]) - cv::countNonZero(r.silhouettes[i].mask) : 0);
    }
    j["segmentation"] = {{"views", views}, {"rounds", rounds}, {"dark_excess_cleared_px", cleared}};
  }
  j["kernels"] = kernels::active_kernels().name;
  if (r.registration) {
    const ViewRegistration& g = *r.registration;
    nlohmann::json views = nlohmann::json::array();
    for (const Eigen::Vector2d& v : g.view_mm) views.push_back({v.x(), v.y()});
    j["registration"] = {{"accepted", g.accepted},
                         {"common_mm", {g.common_mm.x(), g.common_mm.y()}},
                         {"view_mm", views},
                         {"incoherence_px", {{"before", g.incoherence_before_px}, {"after", g.incoherence_after_px}}},
                         {"volume_mm3", {{"before", g.volume_before_mm3}, {"after", g.volume_after_mm3}}},
                         {"ms", g.ms}};
  }
  // What the surface rests on and what of the inside is unobserved (engine/pipeline/plan_capture.hpp).
  const ModelEvidence evidence = model_evidence(capture, r);
  const EvidenceShares& ev = evidence.surface;
  const UnobservedVolume& unseen = evidence.volume;
  j["evidence"] = {{"laser", ev.laser},        {"silhouette", ev.silhouette},
                   {"none", ev.none},          {"area_mm2", ev.area},
                   {"volume_mm3", unseen.volume_mm3}, {"unobserved_mm3", unseen.unobserved_mm3},
                   {"unobserved_share", unseen.volume_mm3 > 0 ? unseen.unobserved_mm3 / unseen.volume_mm3 : 0.0}};
  if (eval) {
    const TriangleMesh truth = load_truth(capture_dir, capture);
    const ModelAccuracy sil = evaluate_model(r.beams, r.silhouette_only, extract_model_mesh(r.beams, r.silhouette_only), truth);
    const ModelAccuracy comb = evaluate_model(r.beams, r.combined, r.mesh, truth);
    j["eval"] = {{"silhouette_iou", sil.iou},
                 {"combined_iou", comb.iou},
                 {"missed_fraction", comb.missed_fraction},
                 {"silhouette_missed_fraction", sil.missed_fraction},
                 {"top_rms_mm", comb.top_rms}};
  }
  std::filesystem::create_directories(out);
  io::write_ply(out / "model.ply", r.mesh);
  io::write_point_ply(out / "surface_points.ply", r.surface_points);
  io::write_text_atomically((out / "model.json").string(), j.dump(2) + "\n");
  return j;
}

}  // namespace beamgrasp::app
