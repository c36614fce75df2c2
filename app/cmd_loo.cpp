// `beamgrasp loo CAPTURE`: leave-one-out silhouette agreement (data without ground truth), and the
// held-out views under truth/held_out.json when the capture has them.
#include <cstdio>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "app/commands.hpp"
#include "app/model_options.hpp"
#include "eval/leave_one_out.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "io/capture_io.hpp"
#include "io/image_file.hpp"
#include "io/json_fields.hpp"
#include "io/output_folder.hpp"
#include "io/multiview_import.hpp"

namespace beamgrasp::app {

namespace {
struct LooOptions {
  std::string capture;
  int view = -1;
  ModelOptions model;
  bool json = false;
  double min_median = 0;
  bool peer = false;
  std::string debug;
};

// DIR/NN.png per view left out (agreement_picture) and DIR/pictures.txt, the folder replaced whole.
void write_loo_pictures(const std::string& dir, const Capture& capture, const LeaveOneOut& loo) {
  io::OutputFolder folder(dir, {"pictures.txt"});
  for (const LeaveOneOutView& v : loo.views) {
    char name[32];
    std::snprintf(name, sizeof name, "%02zu.png", v.index);
    io::write_png_file(folder.path() / name,
                       agreement_picture(capture.views[v.index].image, v.model_mask, v.silhouette));
  }
  io::write_text_atomically((folder.path() / "pictures.txt").string(),
                            "beamgrasp loo --debug: NN.png, view NN left out: the model from the other views "
                            "reprojected into it against its silhouette: agreeing (grey), the silhouette missed (red), "
                            "the model outside it (blue), over the view darkened.\n");
  folder.commit();
}

nlohmann::json agreement_json(const SilhouetteAgreement& a) {
  return {{"iou", a.iou}, {"missed", a.missed}, {"extra", a.extra}, {"model_px", a.model_px},
          {"silhouette_px", a.silhouette_px}};
}
}  // namespace

std::function<ExitStatus()> add_loo_command(CLI::App& app) {
  auto opt = std::make_shared<LooOptions>();
  CLI::App* sub = app.add_subcommand(
      "loo", "Leave-one-out: carve with all views but one, reproject into it, compare with its silhouette");
  sub->add_option("capture", opt->capture, "Capture folder")->required();
  sub->add_option("--view", opt->view, "Only this view (index into views)")->check(CLI::NonNegativeNumber);
  add_model_options(*sub, opt->model, ModelOptionsFor::Capture);
  sub->add_flag("--json", opt->json, "Print JSON instead of the table");
  sub->add_flag("--peer", opt->peer,
                "Beside each view, the same leave-one-out from a plain voxel-centre carve of the same silhouettes "
                "at the beam size (each view's own camera, outside_image honoured): how far ahead of the crude "
                "method the model is");
  sub->add_option("--debug", opt->debug,
                  "Also write pictures here: NN.png, where the model from the other views covers view NN's "
                  "silhouette, misses it (red) and lies outside it (blue)");
  sub->add_option("--min-median", opt->min_median, "Exit status 3 when the median IoU is below this")
      ->check(CLI::Range(0.0, 1.0));
  return [opt]() {
    // The pictures' folder refused before any work when it is not ours or holds the capture.
    if (!opt->debug.empty()) io::OutputFolder::check_target(opt->debug, {"pictures.txt"}, {opt->capture});
    const Capture capture = io::read_capture(opt->capture);
    // A view the capture does not have is a value out of its range: bad usage (exit 2).
    if (opt->view >= int(capture.views.size()))
      throw CLI::ValidationError("--view", std::to_string(opt->view) + " is out of range: the capture has " +
                                               std::to_string(capture.views.size()) + " views (0 to " +
                                               std::to_string(capture.views.size() - 1) + ")");
    // Every fold repeats the same warnings (a silhouette at the border, no laser): only errors.
    if (spdlog::get_level() > spdlog::level::debug) spdlog::set_level(spdlog::level::err);
    const ModelSettings s = model_settings(opt->model);
    std::optional<size_t> only;
    if (opt->view >= 0) only = size_t(opt->view);
    const LeaveOneOut loo = leave_one_out(capture, s, only, opt->peer, !opt->debug.empty());
    if (!opt->debug.empty()) write_loo_pictures(opt->debug, capture, loo);
    // Held-out views, when the import left some under truth/: compared with their masks when
    // they have them, else with their own silhouette.
    std::vector<std::string> names;
    const std::vector<View> held = io::read_held_out_views(opt->capture, &names);
    std::vector<SilhouetteAgreement> held_agreement;
    for (size_t i = 0; i < held.size(); ++i) {
      SilhouetteSettings ss = s.silhouettes;
      ss.paper_fill = opt->model.paper;
      const cv::Mat sil = !held[i].mask.empty() ? held[i].mask : extract_silhouette(held[i], i, ss).mask;
      held_agreement.push_back(held_out_agreement(capture, s, held[i], *held[i].camera, sil));
    }
    if (opt->json) {
      nlohmann::json j;
      j["views"] = nlohmann::json::array();
      for (const auto& v : loo.views) {
        nlohmann::json vj = agreement_json(v.agreement);
        vj["view"] = v.index;
        vj["image"] = capture.views[v.index].image_file;
        if (v.peer) vj["peer"] = agreement_json(*v.peer);
        j["views"].push_back(vj);
      }
      j["median_iou"] = loo.median_iou;
      j["min_iou"] = loo.min_iou;
      j["median_missed"] = loo.median_missed;
      if (loo.peer_median_iou) {
        j["peer_median_iou"] = *loo.peer_median_iou;
        j["peer_min_iou"] = *loo.peer_min_iou;
        j["peer_median_missed"] = *loo.peer_median_missed;
      }
      j["held_out"] = nlohmann::json::array();
      for (size_t i = 0; i < held.size(); ++i) {
        nlohmann::json hj = agreement_json(held_agreement[i]);
        hj["name"] = names[i];
        hj["against"] = held[i].mask.empty() ? "silhouette" : "mask";
        j["held_out"].push_back(hj);
      }
      std::cout << j.dump(2) << "\n";
    } else {
      std::printf("view  image            IoU    missed  extra%s\n", opt->peer ? "   voxel peer: IoU  missed" : "");
      for (const auto& v : loo.views) {
        std::printf("%4zu  %-15s  %.3f  %.3f   %.3f", v.index, capture.views[v.index].image_file.c_str(), v.agreement.iou,
                    v.agreement.missed, v.agreement.extra);
        if (v.peer) std::printf("               %.3f  %.3f", v.peer->iou, v.peer->missed);
        std::printf("\n");
      }
      std::printf("median IoU %.3f, lowest %.3f over %zu views; median missed %.4f\n", loo.median_iou, loo.min_iou,
                  loo.views.size(), loo.median_missed);
      if (loo.peer_median_iou)
        std::printf("voxel-centre peer at %.2f mm: median IoU %.3f, lowest %.3f; median missed %.4f\n", s.beam_size,
                    *loo.peer_median_iou, *loo.peer_min_iou, *loo.peer_median_missed);
      for (size_t i = 0; i < held.size(); ++i)
        std::printf("held out %s (against its %s): IoU %.3f, missed %.3f, extra %.3f\n", names[i].c_str(),
                    held[i].mask.empty() ? "silhouette" : "mask", held_agreement[i].iou, held_agreement[i].missed,
                    held_agreement[i].extra);
    }
    if (opt->min_median > 0 && loo.median_iou < opt->min_median) {
      std::fprintf(stderr, "error: median IoU %.3f is below --min-median %.3f\n", loo.median_iou, opt->min_median);
      return ExitStatus::Pipeline;
    }
    return ExitStatus::Ok;
  };
}

}  // namespace beamgrasp::app
