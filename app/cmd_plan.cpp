// `beamgrasp plan CAPTURE --out DIR`: model, then plan a grasp (III), write grasp.json.
#include <cstdio>
#include <filesystem>

#include "app/commands.hpp"
#include "app/model_options.hpp"
#include "app/model_outputs.hpp"
#include "engine/grasp/grasp.hpp"
#include "engine/pipeline/plan_capture.hpp"
#include "eval/face_coverage.hpp"
#include "engine/observe/grasp_observation.hpp"
#include "eval/grasp_eval.hpp"
#include "io/capture_io.hpp"
#include "io/grasp_io.hpp"
#include "io/grasp_picture.hpp"
#include "io/output_folder.hpp"
#include "io/json_fields.hpp"
#include "base/stopwatch.hpp"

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
  ModelOptions model;
  bool eval = false, render = false;
  int top = 1;
  unsigned seed = 1;
  double table_error_mm = 0.0;
};

}  // namespace

std::function<ExitStatus()> add_plan_command(CLI::App& app) {
  auto opt = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan", "Model a capture and plan a grasp: writes the model files and grasp.json (grasp-format.md). "
              "Exits 3 when no grasp is found (grasp.json then says found: false and why).");
  sub->add_option("capture", opt->capture, "Capture folder")->required();
  sub->add_option("--out", opt->out, "Output folder")->required();
  sub->add_option("--gripper", opt->gripper, "Gripper JSON (max_opening, jaw_width, jaw_length, finger_length, "
                                             "finger_thickness, mm); default: Robohand RPL-4-like 60/20/20/45/5");
  sub->add_option("--top", opt->top, "Return the K best grasps (ranked)")->check(CLI::Range(1, 100));
  sub->add_option("--seed", opt->seed, "Seed of the robustness perturbations");
  sub->add_option("--table-error", opt->table_error_mm,
                  "mm the table plane may be off (a calibration's fit.table_plane_rms_mm; the capture format carries "
                  "none): every finger keeps 1 mm plus this above the table, open and closed (default 0)")
      ->check(CLI::Range(0.0, 50.0));
  add_model_options(*sub, opt->model, ModelOptionsFor::Capture);
  sub->add_flag("--render", opt->render, "Write grasp.png: the two chosen patches and the open jaws over the first view");
  sub->add_flag("--eval", opt->eval, "Check the model and the grasp against the capture's truth/");
  return [opt]() {
    // Model and grasp land together or not at all; an existing folder is replaced only when it is
    // a plan's or a model's output.
    io::OutputFolder folder(opt->out, {"grasp.json", "model.json"}, {opt->capture, opt->gripper});
    Capture capture;
    const Gripper gripper = opt->gripper.empty() ? Gripper{} : io::read_gripper(opt->gripper);
    PlanSettings ps = plan_settings(opt->model);
    ps.top_k = opt->top;
    ps.seed = opt->seed;
    ps.table_error_mm = opt->table_error_mm;
    ModelResult modelled = stream_model_from_folder(opt->capture, capture, model_settings(opt->model));
    const CapturePlan planned = plan_capture(capture, std::move(modelled), gripper, ps);
    const ModelResult& model = planned.model;
    const PlanResult& plan = planned.plan;
    const double plan_ms = planned.plan_ms;
    const std::filesystem::path out = folder.path();
    nlohmann::json mj = write_model_outputs(out, opt->capture, capture, model, opt->model.paper, opt->eval);
    io::GraspFileInputs gi;
    gi.plan = &plan;
    gi.gripper = gripper;
    gi.settings = ps;
    gi.robot_from_world = capture.robot_from_world;
    gi.timings_ms = {{"silhouettes", model.ms.silhouettes}, {"carve", model.ms.carve}, {"laser", model.ms.laser},
                     {"combine", model.ms.combine + model.ms.mesh}, {"plan", plan_ms}};
    gi.contact_evidence = planned.contact_evidence;
    gi.looked = "plan models the capture's views as they are (beamgrasp run --views auto takes more)";
    io::write_grasp_file(out / "grasp.json", gi);
    if (opt->render) io::write_grasp_picture(out / "grasp.png", capture, plan, gripper);
    folder.commit();
    if (opt->eval) print_face_coverage(capture, plan, load_truth(opt->capture, capture));
    const double total = model.ms.silhouettes + model.ms.carve + model.ms.laser + model.ms.combine + model.ms.mesh + plan_ms;
    if (plan.grasps.empty()) {
      std::printf("no grasp: %s (%d pairs examined; %.0f ms)\n", plan.reason.c_str(), plan.pairs, total);
      return ExitStatus::Pipeline;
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
      return t.pass() ? ExitStatus::Ok : ExitStatus::Pipeline;
    }
    std::printf("\n");
    print_observation();
    return ExitStatus::Ok;
  };
}

}  // namespace beamgrasp::app
