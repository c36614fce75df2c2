// `beamgrasp plan CAPTURE --out DIR`: model, then plan a grasp (III), write grasp.json.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/commands.hpp"
#include "app/model_outputs.hpp"
#include "engine/grasp.hpp"
#include "engine/face_coverage.hpp"
#include "engine/grasp_eval.hpp"
#include "io/capture_io.hpp"
#include "io/grasp_io.hpp"
#include "io/output_folder.hpp"
#include "io/json_fields.hpp"

namespace beamgrasp::app {

namespace {

// How well the patches follow the true object's faces: one line, the faces a pad can rest on.
void print_face_coverage(const Capture& capture, const PlanResult& plan, const TriangleMesh& truth) {
  std::vector<Eigen::Vector3d> viewpoints;
  for (const View& v : capture.views) viewpoints.push_back(rigid_inverse(v.camera_from_world).topRightCorner<3, 1>());
  const std::vector<FaceCoverage> faces = face_coverage(truth, plan.surface, plan.labels, viewpoints);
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
  int top = 1;
  unsigned seed = 1;
};

// grasp.png: the first view with the surface's patches coloured, the chosen pair bright and the
// open jaws drawn at the grasp (like the paper's Figs. 7 and 10).
void render_grasp(const std::filesystem::path& file, const Capture& capture, const PlanResult& plan,
                  const Gripper& gripper) {
  const View& view = capture.views.front();
  const CameraModel& cam = capture.camera_of(view);
  cv::Mat img;
  if (view.image.channels() == 1) cv::cvtColor(view.image, img, cv::COLOR_GRAY2BGR);
  else img = view.image.clone();
  cv::Mat overlay = img.clone();
  const Grasp* best = plan.grasps.empty() ? nullptr : &plan.grasps.front();
  // Far facets first, so the near ones paint over them.
  std::vector<std::pair<double, int>> order;
  const Eigen::Vector3d eye = camera_centre(view.camera_from_world);
  for (size_t f = 0; f < plan.surface.triangles.size(); ++f)
    order.emplace_back(-(plan.surface.vertices[plan.surface.triangles[f][0]] - eye).norm(), int(f));
  std::sort(order.begin(), order.end());
  for (const auto& [d, f] : order) {
    const int label = plan.labels[f];
    cv::Scalar colour((label * 67) % 200 + 30, (label * 131) % 200 + 30, (label * 197) % 200 + 30);
    if (best && (label == best->contacts[0].patch || label == best->contacts[1].patch)) colour = {0, 255, 255};
    std::vector<cv::Point> pts;
    for (int k = 0; k < 3; ++k) {
      const auto uv = project(cam, view.camera_from_world, plan.surface.vertices[plan.surface.triangles[f][k]]);
      if (!uv) break;
      pts.emplace_back(int(std::lround(uv->x())), int(std::lround(uv->y())));
    }
    if (pts.size() == 3) cv::fillConvexPoly(overlay, pts, colour);
  }
  cv::addWeighted(overlay, 0.6, img, 0.4, 0, img);
  if (best) {
    for (const Box& b : finger_boxes(gripper, gripper.max_opening)) {
      cv::Point c[8];
      bool ok = true;
      for (int k = 0; k < 8; ++k) {
        const auto uv = project(cam, view.camera_from_world, transform_point(best->world_from_tool, corner(b, k)));
        if (!uv) ok = false;
        else c[k] = cv::Point(int(std::lround(uv->x())), int(std::lround(uv->y())));
      }
      if (!ok) continue;
      for (int a = 0; a < 8; ++a)
        for (int bit : {1, 2, 4})
          if (!(a & bit)) cv::line(img, c[a], c[a | bit], cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
    }
    for (const Contact& ct : best->contacts)
      if (const auto uv = project(cam, view.camera_from_world, ct.point))
        cv::circle(img, cv::Point(int(uv->x()), int(uv->y())), 3, cv::Scalar(255, 0, 255), -1);
  }
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  io::write_text_atomically(file.string(), std::string(png.begin(), png.end()));
}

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
  return [opt]() {
    // Model and grasp land together or not at all; an existing folder is replaced only when it is
    // a plan's or a model's output.
    io::OutputFolder folder(opt->out, {"grasp.json", "model.json"});
    Capture capture;
    const Gripper gripper = opt->gripper.empty() ? Gripper{} : io::read_gripper(opt->gripper);
    ModelSettings ms;
    ms.beam_size = opt->beam_size;
    ms.paper = opt->paper;
    const ModelResult model = stream_model_from_folder(opt->capture, capture, ms);
    PlanSettings ps;
    ps.top_k = opt->top;
    ps.seed = opt->seed;
    ps.patches.connected = !opt->paper;
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult plan = plan_grasp(model.mesh, gripper, ps);
    const double plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const std::filesystem::path out = folder.path();
    nlohmann::json mj = write_model_outputs(out, opt->capture, capture, model, opt->paper, opt->eval);
    io::GraspFileInputs gi;
    gi.plan = &plan;
    gi.gripper = gripper;
    gi.settings = ps;
    gi.robot_from_world = capture.robot_from_world;
    gi.timings_ms = {{"silhouettes", model.ms.silhouettes}, {"carve", model.ms.carve}, {"laser", model.ms.laser},
                     {"combine", model.ms.combine + model.ms.mesh}, {"plan", plan_ms}};
    io::write_grasp_file(out / "grasp.json", gi);
    if (opt->render) render_grasp(out / "grasp.png", capture, plan, gripper);
    folder.commit();
    if (opt->eval) print_face_coverage(capture, plan, load_truth(opt->capture, capture));
    const double total = model.ms.silhouettes + model.ms.carve + model.ms.laser + model.ms.combine + model.ms.mesh + plan_ms;
    if (plan.grasps.empty()) {
      std::printf("no grasp: %s (%d pairs examined; %.0f ms)\n", plan.reason.c_str(), plan.pairs, total);
      return int(kPipeline);
    }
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
      return t.pass() ? int(kOk) : int(kPipeline);
    }
    std::printf("\n");
    return int(kOk);
  };
}

}  // namespace beamgrasp::app
