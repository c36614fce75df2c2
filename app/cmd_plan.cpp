// `beamgrasp plan CAPTURE --out DIR`: model, then plan a grasp (III), write grasp.json.
#include <cstdio>
#include <filesystem>

#include "app/commands.hpp"
#include "app/model_outputs.hpp"
#include "engine/grasp/grasp.hpp"
#include "engine/eval/face_coverage.hpp"
#include "engine/observe/grasp_observation.hpp"
#include "engine/eval/grasp_eval.hpp"
#include "io/capture_io.hpp"
#include "io/grasp_io.hpp"
#include "io/grasp_picture.hpp"
#include "io/output_folder.hpp"
#include "io/json_fields.hpp"
#include "kernels/stopwatch.hpp"

namespace beamgrasp::app {

namespace {

// How well the patches follow the true object's faces: one line, the faces a pad can rest on.
void print_face_coverage(const Capture& capture, const PlanResult& plan, const TriangleMesh& truth) {
  const std::vector<FaceCoverage> faces = face_coverage(truth, plan.surface, plan.labels, view_centres(capture));
  std::printf("patches: %zu; faces a pad can rest on, seen: %zu; covered by one patch:", plan.patches.size(),
              faces.size());
  for (const FaceCoverage& f : faces)
    std::printf(" %.0f%% (n %+.2f %+.2f %+.2f, %d patches)", 100 * f.covered, f.normal.x(), f.normal.y(), f.normal.z(),
                f.patches);
  std::printf("\n");
}

struct PlanOptions {
  std::string capture, out, gripper;
  double beam_size = 2.0;
  bool paper = false, eval = false, render = false;
  std::string carve = "lattice";
  std::string surface = "ends";
  bool register_views = false;
  int top = 1;
  unsigned seed = 1;
};

}  // namespace

std::function<int()> add_plan_command(CLI::App& app) {
  auto opt = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan", "Model a capture and plan a grasp: writes the model files and grasp.json (grasp-format.md). "
              "Exits 3 when no grasp is found (grasp.json then says found: false and why).");
  sub->add_option("capture", opt->capture, "Capture folder")->required();
  sub->add_option("--out", opt->out, "Output folder")->required();
  sub->add_option("--gripper", opt->gripper, "Gripper JSON (max_opening, jaw_width, jaw_length, finger_length, "
                                             "finger_thickness, mm); default: Robohand RPL-4-like 60/20/20/45/5");
  sub->add_option("--top", opt->top, "Return the K best grasps (ranked)")->check(CLI::Range(1, 100));
  sub->add_option("--beam-size", opt->beam_size, "Beam side, mm")->check(CLI::Range(0.25, 20.0));
  sub->add_option("--seed", opt->seed, "Seed of the robustness perturbations");
  sub->add_flag("--paper", opt->paper, "The paper's modelling and its global facet grouping");
  sub->add_flag("--render", opt->render, "Write grasp.png: patches and the open jaws over the first view");
  sub->add_flag("--eval", opt->eval, "Check the model and the grasp against the capture's truth/");
  sub->add_option("--surface", opt->surface,
                  "Where the mesh's vertices between beam rows go: ends (default) or silhouettes (see model --help)")
      ->check(CLI::IsMember({"ends", "silhouettes"}));
  sub->add_flag("--register-views", opt->register_views,
                "Before carving, shift the views' poses so that their silhouettes agree (engine/model/view_registration.hpp); "
                  "model.json's registration says what was found and whether it was kept");
  sub->add_option("--carve", opt->carve,
                  "How the views carve: lattice (default: the beams' points tested against the mask, ends "
                  "bisected, as the paper did; --paper always uses it) or contour (the beams crossed with the "
                  "silhouette's boundary, placed between pixel centres where the grey levels put it)")
      ->check(CLI::IsMember({"lattice", "contour"}));
  return [opt]() {
    // Model and grasp land together or not at all; an existing folder is replaced only when it is
    // a plan's or a model's output.
    io::OutputFolder folder(opt->out, {"grasp.json", "model.json"}, {opt->capture, opt->gripper});
    Capture capture;
    const Gripper gripper = opt->gripper.empty() ? Gripper{} : io::read_gripper(opt->gripper);
    ModelSettings ms;
    ms.beam_size = opt->beam_size;
    ms.paper = opt->paper;
    ms.carve.method = opt->carve == "contour" ? CarveMethod::Contour : CarveMethod::Lattice;
    ms.silhouette_vertices = opt->surface == "silhouettes";
    ms.registration.enabled = opt->register_views;
    const ModelResult model = stream_model_from_folder(opt->capture, capture, ms);
    PlanSettings ps;
    ps.top_k = opt->top;
    ps.seed = opt->seed;
    ps.patches.connected = !opt->paper;
    if (opt->paper) ps.pad_seat = 0;  // the paper put the jaw tip on the closing line
    const Stopwatch planning;
    const PlanResult plan = plan_grasp(model.mesh, gripper, ps);
    const double plan_ms = planning.ms();
    const std::filesystem::path out = folder.path();
    nlohmann::json mj = write_model_outputs(out, opt->capture, capture, model, opt->paper, opt->eval);
    io::GraspFileInputs gi;
    gi.plan = &plan;
    gi.gripper = gripper;
    gi.settings = ps;
    gi.robot_from_world = capture.robot_from_world;
    gi.timings_ms = {{"silhouettes", model.ms.silhouettes}, {"carve", model.ms.carve}, {"laser", model.ms.laser},
                     {"combine", model.ms.combine + model.ms.mesh}, {"plan", plan_ms}};
    EvidenceSettings es;
    es.beam_size = model.beams.beam_size;
    gi.contact_evidence = grasp_evidence(plan.surface, surface_evidence(plan.surface, capture, model.silhouettes,
                                                                        model.laser, es),
                                         plan.grasps, gripper);
    gi.looked = "plan models the capture's views as they are (beamgrasp run --views auto takes more)";
    io::write_grasp_file(out / "grasp.json", gi);
    if (opt->render) io::write_grasp_picture(out / "grasp.png", capture, plan, gripper);
    folder.commit();
    if (opt->eval) print_face_coverage(capture, plan, load_truth(opt->capture, capture));
    const double total = model.ms.silhouettes + model.ms.carve + model.ms.laser + model.ms.combine + model.ms.mesh + plan_ms;
    if (plan.grasps.empty()) {
      std::printf("no grasp: %s (%d pairs examined; %.0f ms)\n", plan.reason.c_str(), plan.pairs, total);
      return int(kPipeline);
    }
    // What grasp.json's grasp.observation says, when the pads do not both rest on observed surface.
    const auto print_observation = [&] {
      const GraspObservation seen = judge_grasp_observation(gi.contact_evidence, gi.looked);
      if (!seen.pads_observed) std::printf("pads not both laser-observed: %s\n", seen.why_not.c_str());
    };
    const Grasp& g = plan.grasps.front();
    const Eigen::Vector3d c = g.world_from_tool.topRightCorner<3, 1>();
    std::printf("grasp: width %.1f mm at (%.1f, %.1f, %.1f), common area %.0f mm^2, force closure %s, robustness "
                "%.2f, %d pairs, %zu patches; %.0f ms (paper: 2180 ms nut, 3740 ms bracket)",
                g.width, c.x(), c.y(), c.z(), g.common_area, g.force_closure ? "yes" : "no", g.robustness, plan.pairs,
                plan.patches.size(), total);
    if (opt->eval) {
      const GraspTruthCheck t = check_grasp_on_truth(g, gripper, load_truth(opt->capture, capture), ps.friction);
      std::printf("; on truth: %s (touch %d, closure %d, width %.1f, table %d)", t.pass() ? "PASS" : "FAIL",
                  t.both_touch, t.force_closure, t.true_width, t.clears_table);
      std::printf("\n");
      print_observation();
      return t.pass() ? int(kOk) : int(kPipeline);
    }
    std::printf("\n");
    print_observation();
    return int(kOk);
  };
}

}  // namespace beamgrasp::app
