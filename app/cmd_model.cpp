// `beamgrasp model CAPTURE --out DIR`: the combined solid model of II.D-II.G.
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/debug_pictures.hpp"
#include "app/model_outputs.hpp"
#include "engine/model/model_pipeline.hpp"
#include "io/capture_io.hpp"
#include "io/output_folder.hpp"

namespace beamgrasp::app {

namespace {
struct ModelOptions {
  std::string capture;
  std::string out;
  double beam_size = 2.0;
  bool paper = false;
  bool eval = false;
  std::string debug;
  std::string carve = "lattice";
  std::string surface = "ends";
  bool register_views = false;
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
  sub->add_option("--surface", opt->surface,
                  "Where the mesh's vertices between beam rows go: ends (default: from the beams' interval "
                  "ends; a top between two rows put half way, rims bevelled) or silhouettes (on the silhouettes "
                  "the beams were carved from, rims cut through their edge; see README)")
      ->check(CLI::IsMember({"ends", "silhouettes"}));
  sub->add_flag("--register-views", opt->register_views,
                "Before carving, shift the views' poses so that their silhouettes agree (engine/model/view_registration.hpp); "
                  "model.json's registration says what was found and whether it was kept");
  sub->add_option("--carve", opt->carve,
                  "How the views carve: lattice (default: the beams' points tested against the mask, ends "
                  "bisected, as the paper did; --paper always uses it) or contour (the beams crossed with the "
                  "silhouette's boundary, placed between pixel centres where the grey levels put it)")
      ->check(CLI::IsMember({"lattice", "contour"}));
  sub->add_option("--debug", opt->debug,
                  "Also write pictures here: each view with its silhouette boundary and holes, each laser frame "
                  "with its points");
  return [opt]() {
    // Every output refused before any work when it is not ours, holds the input, or overlaps another.
    if (!opt->debug.empty()) {
      const auto within = [](const std::string& a, const std::string& b) {
        return io::lies_within(std::filesystem::path(a), std::filesystem::path(b));
      };
      if (within(opt->debug, opt->out) || within(opt->out, opt->debug))
        throw CLI::ValidationError("--debug", "'" + opt->debug + "' overlaps --out '" + opt->out +
                                                  "': the pictures need a folder of their own");
      io::OutputFolder::check_target(opt->debug, {"pictures.txt"}, {opt->capture});
    }
    io::OutputFolder out(opt->out, {"model.json"}, {opt->capture});
    Capture capture;
    ModelSettings s;
    s.beam_size = opt->beam_size;
    s.paper = opt->paper;
    s.carve.method = opt->carve == "contour" ? CarveMethod::Contour : CarveMethod::Lattice;
    s.silhouette_vertices = opt->surface == "silhouettes";
    s.registration.enabled = opt->register_views;
    const ModelResult r = stream_model_from_folder(opt->capture, capture, s);
    const nlohmann::json j = write_model_outputs(out.path(), opt->capture, capture, r, opt->paper, opt->eval);
    out.commit();
    if (!opt->debug.empty()) write_debug_pictures(opt->debug, opt->capture, capture, r);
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
