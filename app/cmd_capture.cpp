// `beamgrasp capture --sim`: render a complete capture with the simulated rig.
#include <cstdio>
#include <iostream>
#include <optional>

#include "app/commands.hpp"
#include "base/error.hpp"
#include "io/mesh_io.hpp"
#include "io/output_folder.hpp"
#include "base/stopwatch.hpp"
#include "robot/sim/auto_views.hpp"
#include "robot/sim/object_set.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/capture_renderer.hpp"

namespace beamgrasp::app {

namespace {
struct CaptureOptions {
  bool sim = false;
  std::string object = "hexnut";
  std::string pose = "flat";
  unsigned seed = 1;
  std::string out;
  double elevation = 45.0;
  double laser_spacing = 1.0;
  double noise = 2.0;
  bool no_distortion = false;
  std::string views = "fixed";
  int max_extra_views = 6;
  std::string view_gain = "rim";
  std::string pad = "black";
  int pad_folds = 3;
};

// The cloths `--pad` names (BGR reflectances), as a real photograph's background might be.
std::optional<cv::Vec3d> pad_colour(const std::string& name) {
  if (name == "blue") return cv::Vec3d(0.80, 0.45, 0.40);
  if (name == "green") return cv::Vec3d(0.35, 0.70, 0.30);
  if (name == "grey") return cv::Vec3d(0.50, 0.50, 0.50);
  if (name == "beige") return cv::Vec3d(0.70, 0.80, 0.85);
  return std::nullopt;  // black: the rig's own pad
}
}  // namespace

std::function<ExitStatus()> add_capture_command(CLI::App& app) {
  auto opt = std::make_shared<CaptureOptions>();
  CLI::App* sub = app.add_subcommand("capture", "Acquire a capture folder (capture-format.md)");
  sub->add_flag("--sim", opt->sim, "Use the simulated rig (the only rig so far)")->required();
  sub->add_option("--object", opt->object, "hexnut, bracket, a name of the object set or the household set (as for run), or a mesh file (PLY, STL, OBJ; mm)");
  sub->add_option("--pose", opt->pose, "flat, tilted or random")->check(CLI::IsMember({"flat", "tilted", "random"}));
  sub->add_option("--seed", opt->seed, "Seed of the random pose and the sensor noise");
  sub->add_option("--out", opt->out, "Capture folder to write (replaced atomically)")->required();
  sub->add_option("--elevation", opt->elevation, "Elevation of the 8 circle views, degrees")->check(CLI::Range(5.0, 85.0));
  sub->add_option("--laser-spacing", opt->laser_spacing, "Laser sweep step along X, mm")->check(CLI::Range(0.05, 20.0));
  sub->add_option("--noise", opt->noise, "Sensor noise in the silhouette views, grey levels")->check(CLI::Range(0.0, 50.0));
  sub->add_flag("--no-distortion", opt->no_distortion, "Render without lens distortion");
  sub->add_option("--pad", opt->pad,
                  "The pad under the nine views: black (default, the paper's rig) or a cloth like a real "
                  "photograph's background: blue, green, grey or beige, with folds and a soft shadow (the overview "
                  "and the laser frames keep the black pad)")
      ->check(CLI::IsMember({"black", "blue", "green", "grey", "beige"}));
  sub->add_option("--pad-folds", opt->pad_folds, "With a cloth --pad: how many folds cross each view")
      ->check(CLI::Range(0, 20));
  sub->add_option("--views", opt->views,
                  "fixed: the paper's plan; auto: then the next-best views and laser sweeps the arm can reach "
                  "(chosen on the fixed plan's model, written as ordinary views and frames)")
      ->check(CLI::IsMember({"fixed", "auto"}));
  sub->add_option("--max-extra-views", opt->max_extra_views, "With --views auto: extra views and sweeps at most")
      ->check(CLI::Range(0, 30));
  sub->add_option("--view-gain", opt->view_gain,
                  "With --views auto: what a candidate's expected gain counts: rim (the unobserved surface on its "
                  "rim, the default) or volume (the unobserved volume its lines of sight could carve)")
      ->check(CLI::IsMember({"rim", "volume"}));
  return [opt]() {
    io::OutputFolder::check_target(opt->out, {"capture.json"}, {opt->object});  // before the rendering
    const TriangleMesh mesh = sim::sim_object(opt->object).mesh;
    const sim::PoseKind kind = sim::pose_kind(opt->pose);
    const Pose world_from_object = sim::object_pose(mesh, kind, opt->seed);
    sim::SimRigSettings s;
    s.plan.elevation_deg = opt->elevation;
    s.plan.laser_spacing = opt->laser_spacing;
    s.render.noise_sigma = opt->noise;
    s.render.seed = opt->seed;
    s.lens_distortion = !opt->no_distortion;
    s.robot_from_world = sim::default_robot_from_world();
    if (const auto colour = pad_colour(opt->pad)) {
      sim::PadLook look;
      look.colour = *colour;
      look.folds = opt->pad_folds;
      s.pad_look = look;
    }
    s.progress = [](const std::string& stage, int done, int total) {
      std::fprintf(stderr, "\rrendering %-8s %3d/%-3d", stage.c_str(), done, total);
      if (done == total) std::fprintf(stderr, "\n");
    };
    const Stopwatch watch;
    sim::SimCapture capture = sim::simulate_capture(mesh, world_from_object, s);
    std::string auto_report;
    if (opt->views == "auto") {
      sim::AutoViewSettings a;
      a.extra.choice.max_extra = opt->max_extra_views;
      a.extra.choice.gain = opt->view_gain == "volume" ? NextViewGain::Volume : NextViewGain::RimFacets;
      const sim::AutoViewReport r = sim::add_next_best_views(capture, mesh, world_from_object, s, a);
      const robot::ExtraViewChoice& x = r.choice;
      auto_report = sim::extra_view_json(x);
      std::printf("next-best views: %zu of %zu candidates reachable; took %zu (%zu views, %zu laser frames), "
                  "adding %.1f s of arm time; stopped: %s\n",
                  x.reachable.size(), x.candidates, x.chosen.size(), r.views_added, r.frames_added, x.plan.motion_s,
                  x.plan.stopped.c_str());
      for (const ChosenView& c : x.plan.chosen)
        std::printf("  %s: expected to settle %.0f %s%s\n", x.reachable[c.candidate].name.c_str(), c.area,
                    x.plan.gain == NextViewGain::Volume ? "mm^3" : "mm^2",
                    c.for_pad < 0 ? "" : c.for_pad == 0 ? " (to light the best grasp's pad 0)"
                                                        : " (to light the best grasp's pad 1)");
    }
    sim::write_sim_capture(capture, opt->out, auto_report);
    const double secs = watch.seconds();
    std::printf("wrote %s: %zu views, %zu laser frames (%.1f s)\n", opt->out.c_str(), capture.capture.views.size(),
                capture.capture.laser ? capture.capture.laser->frames.size() : size_t(0), secs);
    return ExitStatus::Ok;
  };
}

}  // namespace beamgrasp::app
