// `beamgrasp bench CAPTURE`: the pipeline timed from decoded images in memory to a planned grasp,
// run several times; the median of each stage, and the ratio to the paper's Table 1 and 4 s budget.
// --json prints the same as one JSON object with each stage's spread. (The full suite, per kernel
// variant, is build/bench/beamgrasp_bench.)
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/model_options.hpp"
#include "engine/pipeline/plan_capture.hpp"
#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "io/capture_io.hpp"
#include "kernels/dispatch.hpp"
#include "base/stopwatch.hpp"

namespace beamgrasp::app {

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// A stage's times over the runs: median, the fastest and slowest, and the interquartile range
// (nearest ranks), so a reader sees how noisy the machine was.
nlohmann::json spread_json(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) { return v.empty() ? 0.0 : v[size_t(q * double(v.size() - 1) + 0.5)]; };
  return {{"median", median(v)}, {"min", v.empty() ? 0.0 : v.front()}, {"max", v.empty() ? 0.0 : v.back()},
          {"q1", rank(0.25)}, {"q3", rank(0.75)}};
}

// The paper's Table 1 time for the object a capture holds, judged by the folder's name (the bundled
// captures and make-datasets.sh name their object); none for any other object.
std::optional<double> paper_seconds_for(const std::string& capture) {
  std::filesystem::path folder = std::filesystem::path(capture).lexically_normal();
  if (!folder.has_filename()) folder = folder.parent_path();  // "datasets/bracket-tilted/"
  const std::string name = folder.filename().string();
  if (name.find("hexnut") != std::string::npos) return 2.18;
  if (name.find("bracket") != std::string::npos) return 3.74;
  return std::nullopt;
}
}  // namespace

std::function<ExitStatus()> add_bench_command(CLI::App& app) {
  struct Options {
    std::string capture;
    int runs = 10;
    ModelOptions model;
    double paper_seconds = 0;  // 0: from the capture's object (paper_seconds_for)
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("bench", "Time modelling and planning on a capture (images decoded first)");
  sub->add_option("capture", opt->capture, "Capture folder")->required();
  sub->add_option("--runs", opt->runs, "Repetitions (the median is reported)")->check(CLI::Range(1, 1000));
  add_model_options(*sub, opt->model, ModelOptionsFor::Capture);
  sub->add_option("--paper-seconds", opt->paper_seconds,
                  "The paper's time for this object (Table 1: 2.18 hex nut, 3.74 bracket; default: from the "
                  "capture folder's name, none for other objects)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--json", opt->json,
                "Print one JSON object instead: the kernels, the runs, each stage's median, min, max and quartiles "
                "(ms), and the ratios to the paper and the 4 s budget");
  return [opt]() {
    const Capture capture = io::read_capture(opt->capture);
    const ModelSettings ms = model_settings(opt->model);
    const PlanSettings ps = plan_settings(opt->model);
    std::vector<double> sil, carve, laser, combine, plan, total;
    for (int i = 0; i < opt->runs; ++i) {
      const Stopwatch whole;
      const ModelResult m = build_model(capture, ms);
      const Stopwatch planning;
      const PlanResult p = plan_on_model(capture, m, Gripper{}, ps);
      plan.push_back(planning.ms());
      total.push_back(whole.ms());
      sil.push_back(m.ms.silhouettes);
      carve.push_back(m.ms.carve);
      laser.push_back(m.ms.laser);
      combine.push_back(m.ms.combine + m.ms.mesh);
      (void)p;
    }
    const double t = median(total);
    const std::optional<double> paper = opt->paper_seconds > 0 ? opt->paper_seconds : paper_seconds_for(opt->capture);
    if (opt->json) {
      nlohmann::json j = {{"capture", opt->capture},
                          {"kernels", kernels::active_kernels().name},
                          {"runs", opt->runs},
                          {"beam_mm", opt->model.beam_size},
                          {"carve", opt->model.carve},
                          {"stages_ms",
                           {{"silhouettes", spread_json(sil)},
                            {"carve", spread_json(carve)},
                            {"laser", spread_json(laser)},
                            {"combine", spread_json(combine)},
                            {"plan", spread_json(plan)},
                            {"total", spread_json(total)}}},
                          {"x_budget_4s", 4000.0 / t}};
      if (paper) j["paper_s"] = *paper, j["x_paper"] = 1000.0 * *paper / t;
      std::printf("%s\n", j.dump(2).c_str());
      return ExitStatus::Ok;
    }
    std::printf("kernels %s; median of %d runs, ms: silhouettes %.1f, carve %.1f, laser %.1f, combine %.1f, plan %.1f, "
                "total %.1f; ",
                kernels::active_kernels().name, opt->runs, median(sil), median(carve), median(laser), median(combine),
                median(plan), t);
    if (paper) std::printf("%.1fx faster than the paper's %.2f s, ", 1000.0 * *paper / t, *paper);
    else std::printf("no paper time for this object (--paper-seconds gives one), ");
    std::printf("%.1fx inside the 4 s budget\n", 4000.0 / t);
    return ExitStatus::Ok;
  };
}

}  // namespace beamgrasp::app
