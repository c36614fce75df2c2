// `beamgrasp model CAPTURE --out DIR`: the combined solid model of II.D-II.G.
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "engine/errors.hpp"
#include "engine/evaluate.hpp"
#include "engine/model_mesh.hpp"
#include "engine/model_pipeline.hpp"
#include "io/capture_io.hpp"
#include "io/json_fields.hpp"
#include "io/mesh_io.hpp"

namespace beamgrasp::app {

namespace {
struct ModelOptions {
  std::string capture;
  std::string out;
  double beam_size = 2.0;
  bool paper = false;
  bool eval = false;
};
}  // namespace

std::function<int()> add_model_command(CLI::App& app) {
  auto opt = std::make_shared<ModelOptions>();
  CLI::App* sub = app.add_subcommand("model", "Build the combined solid model of a capture");
  sub->add_option("capture", opt->capture, "Capture folder")->required();
  sub->add_option("--out", opt->out, "Output folder: model.ply, surface_points.ply, model.json")->required();
  sub->add_option("--beam-size", opt->beam_size, "Beam side, mm")->check(CLI::Range(0.25, 20.0));
  sub->add_flag("--paper", opt->paper, "The paper's method: one interval per beam, outer-contour fill");
  sub->add_flag("--eval", opt->eval, "Compare with the capture's truth/ (synthetic captures)");
  return [opt]() {
    const Capture capture = io::read_capture(opt->capture);
    ModelSettings s;
    s.beam_size = opt->beam_size;
    s.paper = opt->paper;
    const ModelResult r = build_model(capture, s);
    const std::filesystem::path out(opt->out);
    std::filesystem::create_directories(out);
    io::write_ply(out / "model.ply", r.mesh);
    io::write_point_ply(out / "surface_points.ply", r.surface_points);
    nlohmann::json j;
    j["capture"] = opt->capture;
    j["mode"] = opt->paper ? "paper" : "full";
    j["beam_size"] = opt->beam_size;
    j["beams"] = r.beams.beam_count();
    j["non_empty_beams"] = r.combined.non_empty();
    j["surface_points"] = r.surface_points.size();
    j["laser_points"] = r.laser.surface.size();
    j["volume_mm3"] = mesh_volume(r.mesh);
    j["timings_ms"] = {{"silhouettes", r.ms.silhouettes}, {"carve", r.ms.carve}, {"laser", r.ms.laser},
                       {"combine", r.ms.combine}, {"mesh", r.ms.mesh}};
    j["warnings"] = r.warnings;
    if (opt->eval) {
      if (!capture.truth) throw InputError(opt->capture + "/capture.json: truth", "--eval needs a capture with truth");
      const TriangleMesh truth = transformed(io::read_mesh(std::filesystem::path(opt->capture) / capture.truth->mesh_file),
                                             capture.truth->world_from_object);
      const ModelAccuracy sil = evaluate_model(r.beams, r.silhouette_only, extract_model_mesh(r.beams, r.silhouette_only), truth);
      const ModelAccuracy comb = evaluate_model(r.beams, r.combined, r.mesh, truth);
      j["eval"] = {{"silhouette_iou", sil.iou},      {"combined_iou", comb.iou},
                   {"missed_fraction", comb.missed_fraction}, {"silhouette_missed_fraction", sil.missed_fraction},
                   {"top_rms_mm", comb.top_rms}};
    }
    io::write_text_atomically((out / "model.json").string(), j.dump(2) + "\n");
    std::printf("model: %d of %d beams, %zu surface points, volume %.0f mm^3, carve %.1f ms, combine %.1f ms",
                r.combined.non_empty(), r.beams.beam_count(), r.surface_points.size(), mesh_volume(r.mesh), r.ms.carve,
                r.ms.combine);
    if (opt->eval)
      std::printf(", IoU %.3f (silhouettes %.3f), missed %.4f, top RMS %.2f mm", j["eval"]["combined_iou"].get<double>(),
                  j["eval"]["silhouette_iou"].get<double>(), j["eval"]["missed_fraction"].get<double>(),
                  j["eval"]["top_rms_mm"].get<double>());
    std::printf("\n");
    return int(kOk);
  };
}

}  // namespace beamgrasp::app
