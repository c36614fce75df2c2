// `beamgrasp views`: the acquisition plan for any arm, in two steps (docs/views.md). With
// --calibration alone it writes the overview pose; with --overview IMAGE (taken there) it finds the
// object and writes the nine views and the laser sweep, in the order to visit them, each pose as
// robot_from_tool (grasp-format.md's robot_from_world times world_from_tool) with world_from_tool,
// robot_from_flange and the camera_from_world the capture takes beside it, and a capture.json
// to fill in. A user's own script visits them and writes the capture; `beamgrasp plan` takes over.
#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "app/commands.hpp"
#include "engine/core/printable_text.hpp"
#include "io/capture_io.hpp"
#include "io/grasp_io.hpp"
#include "io/image_file.hpp"
#include "io/json_fields.hpp"
#include "io/output_folder.hpp"
#include "robot/cycle/views_plan.hpp"
#include "robot/runs/host_arm.hpp"

namespace beamgrasp::app {

namespace {

using nlohmann::json;

struct ViewsOptions {
  std::string calibration, overview, capture, out, gripper;
  int max_extra_views = 6;
  double frame_period_s = 1.0 / 30.0;
};

// Where each image goes in the capture folder (capture-format.md's names).
std::string file_for(const robot::PlannedPose& p, int view, int frame) {
  char b[32];
  if (p.role == "overview") return "overview.png";
  if (p.role == "view" || p.role == "extra view") {
    std::snprintf(b, sizeof b, "views/%02d.png", view);
    return b;
  }
  std::snprintf(b, sizeof b, "laser/%03d.png", frame);
  return b;
}

json pose_entry(const robot::PlannedPose& p, const robot::Calibration& cal, int view, int frame) {
  const Pose robot_from_tool = p.robot_from_flange * cal.flange_from_tool;
  json j = {{"name", p.name},
            {"role", p.role},
            {"motion", p.motion == robot::MotionKind::Straight ? "straight" : "joint"},
            {"laser", p.laser},
            {"robot_from_tool", io::pose_json(robot_from_tool)},
            {"world_from_tool", io::pose_json(rigid_inverse(cal.robot_from_world) * robot_from_tool)},
            {"robot_from_flange", io::pose_json(p.robot_from_flange)},
            {"camera_from_world", io::pose_json(p.camera_from_world)}};
  if (p.speed_mm_s > 0) j["speed_mm_s"] = p.speed_mm_s;
  if (p.take == robot::TakeAt::Image) j["image"] = file_for(p, view, frame);
  return j;
}

// capture.json as far as the plan knows it: the user's script adds each image it took.
json capture_template(const robot::Calibration& cal, const robot::ViewsPlan& plan) {
  json c = {{"format", "capture/1"}, {"camera", io::camera_json(cal.camera)},
            {"robot_from_world", io::pose_json(cal.robot_from_world)}, {"views", json::array()}};
  if (plan.workspace)
    c["workspace"] = {{"min", io::vector_json(plan.workspace->min)}, {"max", io::vector_json(plan.workspace->max)}};
  c["laser"] = {{"plane_in_camera", io::vector_json(cal.laser_plane_in_camera)},
                {"origin_in_camera", io::vector_json(cal.laser_origin_in_camera)},
                {"frames", json::array()}};
  return c;
}

// The images' names continue a capture's own (extra views are added to it).
json views_json(const ViewsOptions& o, const robot::Calibration& cal, const robot::ViewsPlan& plan, int views = 0,
                int frames = 0) {
  json poses = json::array();
  for (const robot::PlannedPose& p : plan.poses) {
    poses.push_back(pose_entry(p, cal, views, frames));
    if (p.take != robot::TakeAt::Image || p.role == "overview") continue;
    if (p.role == "view" || p.role == "extra view") ++views;
    else ++frames;
  }
  const char* step = !o.capture.empty() ? "extra" : o.overview.empty() ? "overview" : "views";
  json j = {{"format", "views/1"},
            {"step", step},
            {"calibration", std::filesystem::absolute(o.calibration).string()},
            {"poses", poses}};
  if (!o.capture.empty()) j["capture_folder"] = std::filesystem::absolute(o.capture).string();
  if (plan.centre) j["centre"] = io::vector_json(*plan.centre);
  if (plan.sweep_speed_mm_s > 0)
    j["laser_sweep"] = {{"speed_mm_s", plan.sweep_speed_mm_s},
                        {"frame_spacing_mm", plan.frame_spacing_mm},
                        {"frame_period_s", o.frame_period_s}};
  if (!o.overview.empty()) j["capture"] = capture_template(cal, plan);
  return j;
}

}  // namespace

std::function<ExitStatus()> add_views_command(CLI::App& app) {
  auto opt = std::make_shared<ViewsOptions>();
  CLI::App* sub = app.add_subcommand(
      "views",
      "The acquisition plan for any arm (docs/views.md): with --calibration alone, the overview pose; with "
      "--overview IMAGE (taken there), the 9 views and the laser sweep around the object, in the order to visit "
      "them, each as robot_from_tool with world_from_tool beside it, and the capture.json to fill in; with --capture "
      "DIR, the next-best views and sweeps to add to that capture. Exits 3 when the overview shows no object, 5 "
      "when the arm model cannot reach a pose.");
  sub->add_option("--calibration", opt->calibration, "The rig's calibration file (beamgrasp calibrate writes one)")->required();
  CLI::Option* overview = sub->add_option("--overview", opt->overview, "The overview image, taken at the first step's pose");
  sub->add_option("--capture", opt->capture,
                  "A capture folder: the next-best views and laser sweeps for its model and grasps (what run --views "
                  "auto would take), to add to it")
      ->excludes(overview);
  sub->add_option("--max-extra-views", opt->max_extra_views, "With --capture: extra views and sweeps at most")
      ->check(CLI::Range(1, 30));
  sub->add_option("--out", opt->out, "The plan to write (JSON, views/1)")->required();
  sub->add_option("--gripper", opt->gripper, "Gripper JSON (see plan --help): the fingers the arm model keeps off the table");
  sub->add_option("--frame-period", opt->frame_period_s, "The camera's frame period, s: the continuous sweep moves "
                                                         "one frame spacing (1 mm) per frame")
      ->check(CLI::Range(0.001, 10.0));
  return [opt]() {
    io::check_output_file(opt->out);
    const robot::Calibration cal = robot::read_calibration(opt->calibration);
    const Gripper gripper = opt->gripper.empty() ? Gripper{} : io::read_gripper(opt->gripper);
    const robot::HostArm arm(cal, gripper);
    const robot::AcquisitionPlan plan = robot::arm_acquisition_plan();
    robot::ViewsPlan views;
    int first_view = 0, first_frame = 0;
    if (!opt->capture.empty()) {
      const Capture capture = io::read_capture(opt->capture);
      first_view = int(capture.views.size());
      first_frame = capture.laser ? int(capture.laser->frames.size()) : 0;
      robot::ExtraViewsRequest r;
      r.capture = &capture;
      r.gripper = gripper;
      r.choice.max_extra = opt->max_extra_views;
      r.frame_period_s = opt->frame_period_s;
      views = robot::plan_extra_views(arm.planner, cal, arm.home, plan, r);
    } else if (opt->overview.empty()) {
      views = robot::plan_overview(arm.planner, cal, arm.home, plan);
    } else {
      const cv::Mat image = io::read_image_file(opt->overview, cv::IMREAD_GRAYSCALE, "--overview");
      if (image.cols != cal.camera.width || image.rows != cal.camera.height)
        throw InputError(opt->overview, "the overview is " + std::to_string(image.cols) + " x " +
                                            std::to_string(image.rows) + " px, the calibrated camera " +
                                            std::to_string(cal.camera.width) + " x " + std::to_string(cal.camera.height));
      views = robot::plan_views(arm.planner, cal, arm.home, plan, image, opt->frame_period_s);
    }
    io::write_text_atomically(opt->out, views_json(*opt, cal, views, first_view, first_frame).dump(2) + "\n");
    if (!opt->capture.empty())
      std::printf("%zu extra poses (views, and sweeps with their frames) for %s; wrote %s\n", views.poses.size(),
                  printable(opt->capture).c_str(), printable(opt->out).c_str());
    else if (views.centre)
      std::printf("object centre (%.1f, %.1f) mm; %zu poses: 9 views, the laser sweep at %.0f mm/s (or %d frames "
                  "%.0f mm apart); wrote %s\n",
                  views.centre->x(), views.centre->y(), views.poses.size(), views.sweep_speed_mm_s,
                  int(views.poses.size()) - 10, views.frame_spacing_mm, printable(opt->out).c_str());
    else
      std::printf("the overview pose; wrote %s\n", printable(opt->out).c_str());
    return ExitStatus::Ok;
  };
}

}  // namespace beamgrasp::app
