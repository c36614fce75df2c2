// `beamgrasp run`: the whole cycle (calibrate or load a calibration, acquire, model, plan, pick)
// on the simulated workcell or on a controller over a serial line, with progress by stage, each
// stage's time, and whether the pick held. `--out DIR` keeps capture/, grasp.json and run.json.
// The options and the terminal are here; the devices, the cycle and the folder are the robot
// layer's (robot/runs/sim_run.hpp, robot/runs/serial_run.hpp, robot/runs/run_folder.hpp).
#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/commands.hpp"
#include "app/debug_pictures.hpp"
#include "app/model_options.hpp"
#include "engine/core/printable_text.hpp"
#include "io/grasp_io.hpp"
#include "io/output_folder.hpp"
#include "base/stopwatch.hpp"
#include "robot/runs/bridge_run.hpp"
#include "robot/runs/run_folder.hpp"
#include "robot/runs/scene_run_folder.hpp"
#include "robot/runs/serial_run.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/runs/sim_run.hpp"

namespace beamgrasp::app {

namespace fs = std::filesystem;

namespace {

struct RunOptions {
  std::string robot = "sim", object = "hexnut", pose = "flat", out, calibration, camera = "sim", gripper;
  std::vector<std::string> objects;  // several on the table (--objects)
  std::string debug;                 // with --objects: pictures of the objects found in each view
  unsigned seed = 1;
  ModelOptions model;
  ViewOptions views;
  sim::SimErrors errors;
  int baud = 115200;
  bool no_physics = false;
  robot::CameraFormat camera_format;
};

// One wording for the outcome: what the cycle itself knows (held or not), and apart from it what
// the truth says in simulation.
std::string truth_line(const robot::RunOutcome& r) {
  if (!r.truth_geometric && !r.truth_physics) return "";
  const bool truth = r.truth_physics ? *r.truth_physics : *r.truth_geometric;
  std::string s = truth ? "the true object is held" : "the true object is NOT held";
  if (r.truth_physics) s += " (physics: " + r.physics_detail + ")";
  if (r.truth_geometric) s += std::string("; pad rays: ") + (*r.truth_geometric ? "both jaws on the object, force closure" : "fail");
  return s;
}

void print_summary(const robot::RunOutcome& rec, const robot::CycleLog& log) {
  double compute_ms = 0;
  std::printf("stages:\n");
  for (const auto& st : log.stages) {
    std::printf("  %-20s host %9.1f ms   robot %6.1f s\n", st.name.c_str(), st.wall_ms, st.motion_s);
    compute_ms += st.wall_ms;
  }
  std::printf("cycle: robot %.1f s (paper: ~48 s for a whole experiment), host %.0f ms\n", rec.motion_s, compute_ms);
  const std::string truth = truth_line(rec);
  if (!rec.error.empty()) {
    std::printf("pick: not made (stopped)\n");
    std::fprintf(stderr, "error: %s\n", rec.error.c_str());
    if (rec.stop_confirmed)
      std::fprintf(stderr, "%s\n", robot::stop_words(*rec.stop_confirmed).c_str());
  } else if (rec.result.pick.held) {
    std::printf("pick: held\n");
  } else {
    std::printf("pick: not held\n");
    std::fprintf(stderr, "pick failed: %s\n", rec.result.pick.reason.c_str());
  }
  if (!truth.empty()) std::printf("truth: %s\n", truth.c_str());
}

// Several objects: each attempt's verdict, then whether the table was cleared.
void print_scene_summary(const sim::SceneRunOutcome& o) {
  for (size_t a = 0; a < o.attempts.size(); ++a) {
    const sim::SceneAttemptRecord& r = o.attempts[a];
    const std::string what = r.true_object >= 0 ? o.layout[size_t(r.true_object)].object.name : "-";
    std::printf("attempt %zu: %-8s %-10s (%zu on the table, %zu modelled) %s\n", a + 1, r.verdict.c_str(), what.c_str(),
                r.on_table.size(), r.cycle.scene.objects.size(), printable(r.reason, 300).c_str());
  }
  if (o.cleared)
    std::printf("table: cleared, %d objects in %zu attempts (robot %.1f s, host %.0f ms)\n", o.picked, o.attempts.size(),
                o.motion_s, o.host_ms);
  else
    std::printf("table: NOT cleared: %s\n", o.reason.c_str());
  if (!o.error.empty()) std::fprintf(stderr, "error: %s\n", o.error.c_str());
}

// `run --objects`: the clearing loop on the simulated table.
ExitStatus run_scene(const RunOptions& opt, const std::optional<robot::Calibration>& loaded, const Gripper& gripper,
                     robot::CycleLog& log) {
  sim::SceneRunSpec spec;
  for (const std::string& name : opt.objects) spec.objects.push_back(sim::sim_object(name));
  spec.seed = opt.seed;
  spec.errors = opt.errors;
  spec.calibration = loaded;
  spec.gripper = gripper;
  spec.model = model_choice(opt.model);
  spec.physics = !opt.no_physics;
  // The inputs an output may not replace: the calibration, the gripper and every mesh file named.
  std::vector<std::filesystem::path> inputs{opt.calibration, opt.gripper};
  inputs.insert(inputs.end(), opt.objects.begin(), opt.objects.end());
  std::optional<io::OutputFolder> folder;
  if (!opt.out.empty()) folder.emplace(opt.out, std::vector<std::string>{"run.json"}, inputs);
  if (!opt.debug.empty()) io::OutputFolder::check_target(opt.debug, {"pictures.txt"}, inputs);
  const sim::SceneRunOutcome outcome = sim::run_sim_scene(spec, log);
  if (folder) {
    const robot::SceneRunRequest request{opt.robot, opt.objects, opt.seed, opt.errors, opt.calibration};
    robot::write_scene_run_folder(folder->path(), request, outcome, log);
    folder->commit();
  }
  if (!opt.debug.empty()) write_scene_pictures(opt.debug, outcome);
  print_scene_summary(outcome);
  return outcome.exit_status;
}

}  // namespace

std::function<ExitStatus()> add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand(
      "run", "The whole cycle: calibrate (or --calibration), acquire, model, plan and pick, with each stage's time. "
             "Exits 0 when the pick held, 3 when it did not (or nothing was found), 5 when the robot refused or "
             "faulted (it says whether the stop was confirmed; the capture and log so far are kept).");
  sub->add_option("--robot", opt->robot,
                  "sim; serial:DEVICE (a controller or the emulator's pseudo-terminal); bridge:COMMAND (a program "
                  "that drives any arm, camera and laser over its stdin and stdout) or bridge:tcp://HOST:PORT (one "
                  "already listening): docs/robot-bridge.md");
  CLI::Option* object_option = sub->add_option("--object", opt->object, "hexnut, bracket, a name of the object set (cylinder, box, ...) or of the household set (can, bottle, mug, carton, soap, scissors, wrench, banana, drill), or a mesh file (PLY, STL, OBJ; mm): the scene on the table");
  CLI::Option* objects_option =
      sub->add_option("--objects", opt->objects,
                      "--robot sim: several objects on the table (2 to 5, comma-separated, each as --object takes "
                      "it), laid out by the seed in a 160 mm disc and settled; the run picks them one by one until "
                      "the table is clear (exits 0 when it is, 3 when it is not; run.json lists every attempt)")
          ->delimiter(',')
          ->expected(2, 5);
  sub->add_option("--debug", opt->debug,
                  "With --objects: pictures into DIR, AA-VV.png for attempt AA and view VV, each object the model "
                  "was separated into outlined and numbered as run.json lists them")
      ->needs(objects_option);
  objects_option->excludes(object_option);
  sub->add_option("--pose", opt->pose, "flat, tilted or random")->check(CLI::IsMember({"flat", "tilted", "random"}));
  sub->add_option("--seed", opt->seed, "Seed of the random pose, the sensor noise and the simulated errors");
  CLI::Option* out_option = sub->add_option("--out", opt->out, "Keep the run: DIR/capture/, DIR/grasp.json, DIR/run.json, DIR/calibration.json");
  sub->add_option("--calibration", opt->calibration, "Calibration file to load (else: calibrate on the simulated rig)");
  sub->add_option("--camera", opt->camera,
                  "sim: the rendered camera (serial runs: rendered at the pose the controller reports); aravis:NAME: a "
                  "GenICam camera through Aravis (aravis:fake with --robot sim: the renders served over GigE Vision on "
                  "the loopback); serial runs also take an OpenCV VideoCapture source (device index or path)");
  sub->add_option("--pixel-format", opt->camera_format.pixel_format,
                  "aravis cameras: a GenICam pixel format (Mono8, RGB8, BayerRG8, ...); auto: colour where the camera has it");
  sub->add_option("--exposure-us", opt->camera_format.exposure_us, "aravis cameras: the exposure, microseconds (0: as set)")
      ->check(CLI::Range(0.0, 10e6));
  sub->add_option("--baud", opt->baud, "serial runs: baud rate")->check(CLI::IsMember({9600, 19200, 38400, 57600, 115200}));
  sub->add_option("--gripper", opt->gripper, "Gripper JSON (see plan --help)");
  add_model_options(*sub, opt->model, ModelOptionsFor::Run);
  add_view_options(*sub, opt->views);
  sub->add_option("--pose-error-mm", opt->errors.pose_mm, "sim: robot pose error per move, mm (1 sigma per axis)")
      ->check(CLI::Range(0.0, 20.0));
  sub->add_option("--pose-error-deg", opt->errors.pose_deg, "sim: robot pose error per move, degrees")->check(CLI::Range(0.0, 10.0));
  sub->add_option("--hand-eye-error-mm", opt->errors.hand_eye_mm, "sim: error added to the calibrated camera-to-wrist, mm")
      ->check(CLI::Range(0.0, 20.0));
  sub->add_option("--hand-eye-error-deg", opt->errors.hand_eye_deg, "sim: the same, degrees")->check(CLI::Range(0.0, 10.0));
  sub->add_flag("--no-physics", opt->no_physics, "sim: judge the hold by rays from the pads only, not by the physics "
                                                 "simulation (MuJoCo: close with 30 N, lift 100 mm, hold 1 s, shake)");
  sub->add_option("--laser-timing-ms", opt->errors.laser_timing_ms, "sim: laser frames exposed this late after their stamp")
      ->check(CLI::Range(-200.0, 200.0));
  return [opt, out_option, objects_option]() {
    const Stopwatch since_start;
    robot::CycleLog log;
    log.progress = [&](const std::string& line) {
      std::printf("[%6.1f s] %s\n", since_start.seconds(), line.c_str());
      std::fflush(stdout);
    };

    if (objects_option->count() > 0) {
      if (opt->robot != "sim") throw CLI::ValidationError("--objects", "several objects are simulated only: --robot sim");
      if (opt->views.views != "fixed")
        throw CLI::ValidationError("--objects", "--views auto is for one object; a scene is observed whole after each pick");
      if (opt->camera != "sim") throw CLI::ValidationError("--objects", "the scene is rendered by --camera sim only");
      Gripper gripper;
      if (!opt->gripper.empty()) gripper = io::read_gripper(opt->gripper);
      std::optional<robot::Calibration> loaded;
      if (!opt->calibration.empty()) loaded = robot::read_calibration(opt->calibration);
      return run_scene(*opt, loaded, gripper, log);
    }
    const sim::SimObject object = sim::sim_object(opt->object);
    const sim::PoseKind kind = sim::pose_kind(opt->pose);
    opt->errors.seed = opt->seed;
    const bool serial = opt->robot.rfind("serial:", 0) == 0;
    const bool bridge = opt->robot.rfind("bridge:", 0) == 0;
    if (!serial && !bridge && opt->robot != "sim")
      throw CLI::ValidationError("--robot", "expected sim, serial:DEVICE or bridge:COMMAND, got '" + printable(opt->robot, 200) + "'");
    if (bridge && opt->robot.size() == 7) throw CLI::ValidationError("--robot", "bridge: needs a command or tcp://HOST:PORT");
    if (!serial && !bridge && opt->camera != "sim" && opt->camera != "aravis:fake")
      throw CLI::ValidationError("--camera", "--robot sim takes sim or aravis:fake, got '" + printable(opt->camera, 200) + "'");
    if ((serial || bridge) && opt->calibration.empty())
      throw CLI::ValidationError("--calibration", std::string("a ") + (serial ? "serial" : "bridge") +
                                                      " run needs a calibration file (beamgrasp calibrate writes one)");
    // The whole run lands as one folder (run.json with everything it names), also when the pick
    // failed or the robot stopped; a crash leaves the old folder as it was.
    std::optional<io::OutputFolder> folder;
    if (out_option->count() > 0)
      folder.emplace(opt->out, std::vector<std::string>{"run.json"},
                     std::vector<std::filesystem::path>{opt->calibration, opt->gripper, opt->object,
                                                        serial ? opt->robot.substr(7) : std::string()});
    Gripper gripper;
    if (!opt->gripper.empty()) gripper = io::read_gripper(opt->gripper);
    std::optional<robot::Calibration> loaded;
    if (!opt->calibration.empty()) loaded = robot::read_calibration(opt->calibration);

    robot::RunOutcome outcome;
    if (bridge) {
      robot::BridgeRunSpec spec;
      spec.target = opt->robot.substr(7);
      spec.calibration = *loaded;
      spec.gripper = gripper;
      spec.model = model_choice(opt->model);
      spec.look = look_again(opt->views);
      if (opt->camera != "sim") spec.camera = opt->camera;
      spec.camera_format = opt->camera_format;
      outcome = robot::run_bridge_cycle(spec, log);
    } else if (!serial) {
      sim::SimRunSpec spec;
      spec.object = object;
      spec.pose = kind;
      spec.seed = opt->seed;
      spec.errors = opt->errors;
      spec.calibration = loaded;
      spec.gripper = gripper;
      spec.model = model_choice(opt->model);
      spec.physics = !opt->no_physics;
      spec.look = look_again(opt->views);
      spec.camera = opt->camera;
      spec.camera_format = opt->camera_format;
      outcome = sim::run_sim_cycle(spec, log);
    } else {
      robot::SerialRunSpec spec;
      spec.device = opt->robot.substr(7);
      spec.baud = opt->baud;
      spec.camera = opt->camera;
      spec.camera_format = opt->camera_format;
      spec.object = object;
      spec.world_from_object = sim::object_pose(object.mesh, kind, opt->seed);
      spec.calibration = *loaded;
      spec.gripper = gripper;
      spec.model = model_choice(opt->model);
      spec.seed = opt->seed;
      spec.look = look_again(opt->views);
      outcome = robot::run_serial_cycle(spec, log);
    }
    const robot::RunRequest request{opt->robot, opt->object, opt->pose, opt->seed, opt->errors, opt->calibration};
    const io::RunReport report = robot::run_report(request, outcome, log);
    if (folder) {
      robot::write_run_folder(folder->path(), report, outcome, object.mesh, gripper);
      folder->commit();
    }
    print_summary(outcome, log);
    return outcome.exit_status;
  };
}

}  // namespace beamgrasp::app
