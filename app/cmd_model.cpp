// `beamgrasp model CAPTURE --out DIR`: the combined solid model of II.D-II.G.
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/debug_pictures.hpp"
#include "app/model_options.hpp"
#include "app/model_outputs.hpp"
#include "engine/model/model_pipeline.hpp"
#include "io/capture_io.hpp"
#include "io/output_folder.hpp"

namespace beamgrasp::app {

namespace {
struct ModelCommandOptions {
  std::string capture;
  std::string out;
  ModelOptions model;
  bool eval = false;
  std::string debug;
};
}  // namespace

std::function<ExitStatus()> add_model_command(CLI::App& app) {
  auto opt = std::make_shared<ModelCommandOptions>();
  CLI::App* sub = app.add_subcommand("model", "Build the combined solid model of a capture");
  sub->add_option("capture", opt->capture, "Capture folder")->required();
  sub->add_option("--out", opt->out, "Output folder: model.ply, surface_points.ply, model.json")->required();
  add_model_options(*sub, opt->model, ModelOptionsFor::Capture);
  sub->add_flag("--eval", opt->eval, "Compare with the capture's truth/ (synthetic captures)");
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
    const ModelSettings s = model_settings(opt->model);
    const ModelResult r = stream_model_from_folder(opt->capture, capture, s);
    const nlohmann::json j = write_model_outputs(out.path(), opt->capture, capture, r, opt->model.paper, opt->eval);
    out.commit();
    if (!opt->debug.empty()) write_debug_pictures(opt->debug, opt->capture, capture, r, s);
    std::printf("model: %d of %d beams, %zu surface points, volume %.0f mm^3, carve %.1f ms, combine %.1f ms",
                r.combined.non_empty(), r.beams.beam_count(), r.surface_points.size(), mesh_volume(r.mesh), r.ms.carve,
                r.ms.combine);
    if (opt->eval)
      std::printf(", IoU %.3f (silhouettes %.3f), missed %.4f, top RMS %.2f mm", j["eval"]["combined_iou"].get<double>(),
                  j["eval"]["silhouette_iou"].get<double>(), j["eval"]["missed_fraction"].get<double>(),
                  j["eval"]["top_rms_mm"].get<double>());
    std::printf("\n");
    return ExitStatus::Ok;
  };
}

}  // namespace beamgrasp::app
