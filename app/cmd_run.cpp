// `beamgrasp run`: the whole cycle (calibrate or load a calibration, acquire, model, plan, pick)
// on the simulated workcell or on a controller over a serial line, with progress by stage, each
// stage's time, and whether the pick held. `--out DIR` keeps capture/, grasp.json and run.json.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "engine/errors.hpp"
#include "engine/evaluate.hpp"
#include "io/capture_io.hpp"
#include "io/grasp_io.hpp"
#include "io/json_fields.hpp"
#include "io/mesh_io.hpp"
#include "io/output_folder.hpp"
#include "robot/cycle/calibrate.hpp"
#include "robot/cycle/run_cycle.hpp"
#include "robot/serial/errors.hpp"
#include "robot/serial/serial_robot.hpp"
#include "robot/sim/objects.hpp"
#include "robot/sim/rig.hpp"
#include "robot/sim/sim_run.hpp"
#include "robot/sim/workcell.hpp"
#include "robot/video_camera.hpp"

namespace beamgrasp::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct RunOptions {
  std::string robot = "sim", object = "hexnut", pose = "flat", out, calibration, camera = "sim", gripper;
  unsigned seed = 1;
  double beam_size = 2.0;
  sim::SimErrors errors;
  int baud = 115200;
  bool no_physics = false;
};

// Sends the laser command to the controller and tells the simulated camera (serial runs with a
// rendered camera).
class TeeLaser : public robot::Laser {
 public:
  TeeLaser(robot::Laser& a, robot::Laser& b) : a_(a), b_(b) {}
  void set(bool on) override {
    a_.set(on);
    b_.set(on);
  }

 private:
  robot::Laser &a_, &b_;
};

json errors_json(const sim::SimErrors& e) {
  return {{"robot_pose_mm", e.pose_mm}, {"robot_pose_deg", e.pose_deg}, {"hand_eye_mm", e.hand_eye_mm},
          {"hand_eye_deg", e.hand_eye_deg}, {"laser_timing_ms", e.laser_timing_ms}, {"seed", e.seed}};
}

json calibration_json(const robot::Calibration& c, const std::string& source) {
  return {{"source", source}, {"reprojection_px", c.reprojection_px}, {"laser_plane_rms_mm", c.laser_plane_rms_mm},
          {"images", c.images}};
}

// What a run leaves for its report, from either path (simulated workcell or serial line).
struct RunRecord {
  robot::Calibration cal, used;      // as calibrated or loaded; as used (with the hand-eye error)
  std::string cal_source;
  Pose world_from_object = Pose::Identity();
  robot::CycleResult result;
  std::string error;                 // what stopped the cycle
  int status = kOk;
  double motion_s = 0;
  std::optional<bool> truth_geometric, truth_physics;  // simulation: the truth about a reported hold
  std::string physics_detail, failure_stage, failure_reason;
  std::optional<ModelAccuracy> accuracy;
  bool simulated_camera = true;      // the capture has truth/ (a rendered camera)
  std::optional<bool> stop_confirmed;  // after an error: did the robot confirm that it stopped?
};

// What run.json, the log and the exit message say after an error.
std::string stop_words(bool confirmed) { return confirmed ? "stop confirmed" : "stop NOT confirmed: power the arm down"; }

// The cycle over a serial line: the controller (or its emulator) drives the arm; the camera is
// rendered at the pose the controller reports, or a real one.
void run_serial(const RunOptions& opt, const sim::SimObject& object, const Pose& world_from_object,
                const Gripper& gripper, const robot::Calibration& cal, robot::CycleLog& log, RunRecord& rec) {
  using Clock = std::chrono::steady_clock;
  const robot::ArmKinematics& arm = sim::default_arm();
  sim::WorkcellSettings ws;
  ws.gripper = gripper;
  ws.render.seed = opt.seed;
  rec.cal = cal;
  rec.cal_source = opt.calibration;
  rec.used = cal;
  const sim::RigAsBuilt built = sim::rig_as_built(arm, true, ws.build_seed);
  robot::MotionPlanner planner(arm, cal.robot_from_world,
                               robot::default_flange_body(cal.flange_from_camera, built.flange_from_laser,
                                                          cal.flange_from_tool, ws.gripper.max_opening, ws.limits),
                               ws.limits);
  robot::RaplDriver driver(robot::open_serial(opt.robot.substr(7), opt.baud), robot::RaplDriver::Options{});
  robot::SerialRobot robot(driver, planner, ws.gripper.max_opening);
  robot::SerialLaser serial_laser(driver);
  std::unique_ptr<sim::SimWorld> world;
  sim::SimLaser sim_laser;
  std::unique_ptr<TeeLaser> tee;
  std::unique_ptr<robot::Camera> camera;
  robot::Laser* laser = &serial_laser;
  std::function<cv::Mat()> true_mask;
  if (opt.camera == "sim") {
    world = std::make_unique<sim::SimWorld>(built, object.mesh, world_from_object);
    tee = std::make_unique<TeeLaser>(serial_laser, sim_laser);
    laser = tee.get();
    const auto t0 = Clock::now();
    sim::CameraMount mount{[&robot](double t) { return robot.flange_at(t); },
                           [t0] { return std::chrono::duration<double>(Clock::now() - t0).count(); }, [](double) {}};
    auto sc = std::make_unique<sim::SimCamera>(*world, mount, sim_laser, ws.render);
    true_mask = [p = sc.get()] { return p->last_true_mask(); };
    camera = std::move(sc);
  } else {
    camera = std::make_unique<robot::VideoCamera>(opt.camera);
    rec.simulated_camera = false;
  }
  robot::Rig rig{robot, *camera, *laser, planner, cal};
  robot::CycleSettings cs;
  cs.gripper = gripper;
  cs.model.beam_size = opt.beam_size;
  cs.pick.width_tolerance_mm = robot::pick_width_tolerance(cs.pick, opt.beam_size);
  // A rendered camera behind a real-time controller grabs a frame per render: sweep slower so the
  // frames stay about 1 mm apart.
  if (opt.camera == "sim") cs.acquire.sweep_speed_mm_s = 10.0;
  try {
    robot::run_cycle(rig, cs, log, rec.result, true_mask);
    rec.status = rec.result.pick.held ? kOk : kPipeline;
    if (!rec.result.pick.held) {
      rec.failure_stage = rec.result.plan.grasps.empty() ? "plan" : "pick";
      rec.failure_reason = rec.result.pick.reason;
    }
  } catch (const robot::RobotError& e) {
    rec.error = e.what();
    rec.status = kRobot;
    rec.failure_stage = "robot";
  } catch (const PipelineError& e) {
    rec.error = e.what();
    rec.status = kPipeline;
    rec.failure_stage = "model";
  }
  if (!rec.error.empty()) {
    rec.failure_reason = rec.error;
    log.event("stopping: " + rec.error);
    try {
      rec.stop_confirmed = robot.stop();
    } catch (const std::exception& e) {
      rec.stop_confirmed = false;
      log.event(std::string("the stop command failed: ") + e.what());
    }
    log.event(stop_words(*rec.stop_confirmed));
  }
  rec.motion_s = robot.motion_seconds();
  if (rec.result.model)
    rec.accuracy = evaluate_model(rec.result.model->beams, rec.result.model->combined, rec.result.model->mesh,
                                  transformed(object.mesh, world_from_object));
}

// One wording for the outcome: what the cycle itself knows (held or not), and apart from it what
// the truth says in simulation.
std::string truth_line(const RunRecord& r) {
  if (!r.truth_geometric && !r.truth_physics) return "";
  const bool truth = r.truth_physics ? *r.truth_physics : *r.truth_geometric;
  std::string s = truth ? "the true object is held" : "the true object is NOT held";
  if (r.truth_physics) s += " (physics: " + r.physics_detail + ")";
  if (r.truth_geometric) s += std::string("; pad rays: ") + (*r.truth_geometric ? "both jaws on the object, force closure" : "fail");
  return s;
}

// Writes run.json and the rest into `out` (empty: nothing is kept).
void write_run_outputs(const RunOptions& opt, const fs::path& out, const sim::SimObject& object, RunRecord& rec,
                       const robot::CycleLog& log) {
  const double motion_s = rec.motion_s;
  double compute_ms = 0;
  json stages = json::array();
  for (const auto& st : log.stages) {
    stages.push_back({{"name", st.name}, {"wall_ms", st.wall_ms}, {"motion_s", st.motion_s}});
    compute_ms += st.wall_ms;
  }
  json run;
  run["format"] = "run/1";
  run["robot"] = opt.robot;
  run["object"] = opt.object;
  run["pose"] = opt.pose;
  run["seed"] = opt.seed;
  run["errors"] = errors_json(opt.errors);
  run["calibration"] = calibration_json(rec.cal, rec.cal_source);
  run["stages"] = stages;
  run["motion_s"] = motion_s;
  run["wall_ms"] = compute_ms;
  run["events"] = log.events;
  const bool held = rec.result.pick.held;
  const bool unconfirmed = rec.stop_confirmed && !*rec.stop_confirmed;
  run["status"] = unconfirmed ? "stop not confirmed" : !rec.error.empty() ? "stopped" : held ? "held" : "not held";
  if (!rec.error.empty()) run["error"] = rec.error;
  if (rec.stop_confirmed) run["stop"] = stop_words(*rec.stop_confirmed).substr(5);  // "confirmed" / "NOT confirmed: ..."
  if (!rec.failure_stage.empty()) run["failure"] = {{"stage", rec.failure_stage}, {"reason", rec.failure_reason}};
  json pick = {{"held", held}, {"rank", rec.result.pick.rank}, {"reason", rec.result.pick.reason}};
  json attempts = json::array();
  for (const auto& a : rec.result.pick.attempts)
    attempts.push_back({{"rank", a.rank}, {"jaws_flipped", a.flipped}, {"outcome", a.outcome},
                        {"planned_width", a.planned_width}, {"measured_width", a.measured_width}});
  pick["attempts"] = attempts;
  if (rec.truth_geometric || rec.truth_physics) {
    json truth;
    if (rec.truth_geometric) truth["pad_rays"] = *rec.truth_geometric;
    if (rec.truth_physics) {
      truth["physics"] = *rec.truth_physics;
      truth["physics_detail"] = rec.physics_detail;
    }
    pick["truth"] = truth;
    pick["held_on_truth"] = rec.truth_physics ? *rec.truth_physics : *rec.truth_geometric;
  }
  run["pick"] = pick;
  if (rec.accuracy)
    run["model"] = {{"triangles", rec.result.model->mesh.triangles.size()}, {"combined_iou", rec.accuracy->iou},
                    {"missed_fraction", rec.accuracy->missed_fraction}, {"top_rms_mm", rec.accuracy->top_rms}};
  if (out.empty()) return;
  Capture& c = rec.result.acquisition.capture;
  if (!c.views.empty()) {
    if (rec.simulated_camera) {
      c.truth = Truth{"truth/object.ply", rec.world_from_object};
      sim::SimCapture sc{c, object.mesh, rec.result.acquisition.true_masks};
      sim::write_sim_capture(sc, out / "capture");
    } else {
      io::write_capture(c, out / "capture");
    }
  }
  if (rec.result.model) {
    io::GraspFileInputs gi;
    gi.plan = &rec.result.plan;
    gi.gripper = opt.gripper.empty() ? Gripper{} : io::read_gripper(opt.gripper);
    gi.settings = robot::CycleSettings{}.plan;
    gi.robot_from_world = rec.used.robot_from_world;
    const auto& ms = rec.result.model->ms;
    gi.timings_ms = {{"silhouettes", ms.silhouettes}, {"carve", ms.carve}, {"laser", ms.laser}, {"combine", ms.combine + ms.mesh}};
    io::write_grasp_file(out / "grasp.json", gi);
    io::write_ply(out / "model.ply", rec.result.model->mesh);
  }
  // Controller text is escaped where it enters; replace any byte that is still not UTF-8.
  io::write_text_atomically((out / "run.json").string(),
                            run.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

void print_summary(const RunRecord& rec, const robot::CycleLog& log) {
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
      std::fprintf(stderr, "%s\n", stop_words(*rec.stop_confirmed).c_str());
  } else if (rec.result.pick.held) {
    std::printf("pick: held\n");
  } else {
    std::printf("pick: not held\n");
    std::fprintf(stderr, "pick failed: %s\n", rec.result.pick.reason.c_str());
  }
  if (!truth.empty()) std::printf("truth: %s\n", truth.c_str());
}

}  // namespace

std::function<int()> add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand(
      "run", "The whole cycle: calibrate (or --calibration), acquire, model, plan and pick, with each stage's time. "
             "Exits 0 when the pick held, 3 when it did not (or nothing was found), 5 when the robot refused or "
             "faulted (it says whether the stop was confirmed; the capture and log so far are kept).");
  sub->add_option("--robot", opt->robot, "sim, or serial:DEVICE (a controller or the emulator's pseudo-terminal)");
  sub->add_option("--object", opt->object, "hexnut, bracket, or a mesh file (PLY, STL, OBJ; mm): the scene on the table");
  sub->add_option("--pose", opt->pose, "flat, tilted or random")->check(CLI::IsMember({"flat", "tilted", "random"}));
  sub->add_option("--seed", opt->seed, "Seed of the random pose, the sensor noise and the simulated errors");
  CLI::Option* out_option = sub->add_option("--out", opt->out, "Keep the run: DIR/capture/, DIR/grasp.json, DIR/run.json, DIR/calibration.json");
  sub->add_option("--calibration", opt->calibration, "Calibration file to load (else: calibrate on the simulated rig)");
  sub->add_option("--camera", opt->camera, "serial runs: 'sim' renders the scene at the controller's pose, else an "
                                           "OpenCV VideoCapture source (device index or path)");
  sub->add_option("--baud", opt->baud, "serial runs: baud rate")->check(CLI::IsMember({9600, 19200, 38400, 57600, 115200}));
  sub->add_option("--gripper", opt->gripper, "Gripper JSON (see plan --help)");
  sub->add_option("--beam-size", opt->beam_size, "Beam side, mm")->check(CLI::Range(0.25, 20.0));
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
  return [opt, out_option]() {
    using Clock = std::chrono::steady_clock;
    const auto t_start = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t_start).count(); };
    robot::CycleLog log;
    log.progress = [&](const std::string& line) { std::printf("[%6.1f s] %s\n", elapsed(), line.c_str()); std::fflush(stdout); };

    const sim::SimObject object = sim::sim_object(opt->object);
    const sim::PoseKind kind = sim::pose_kind(opt->pose);
    opt->errors.seed = opt->seed;
    const bool serial = opt->robot.rfind("serial:", 0) == 0;
    if (!serial && opt->robot != "sim") throw CLI::ValidationError("--robot", "expected sim or serial:DEVICE, got '" + opt->robot + "'");
    if (serial && opt->calibration.empty())
      throw CLI::ValidationError("--calibration", "a serial run needs a calibration file (beamgrasp calibrate writes one)");
    // The whole run lands as one folder (run.json with everything it names), also when the pick
    // failed or the robot stopped; a crash leaves the old folder as it was.
    std::optional<io::OutputFolder> folder;
    if (out_option->count() > 0) folder.emplace(opt->out, std::vector<std::string>{"run.json"});
    const fs::path out = folder ? folder->path() : fs::path();
    Gripper gripper;
    if (!opt->gripper.empty()) gripper = io::read_gripper(opt->gripper);
    std::optional<robot::Calibration> loaded;
    if (!opt->calibration.empty()) loaded = robot::read_calibration(opt->calibration);

    RunRecord rec;
    if (!serial) {
      sim::SimRunSpec spec;
      spec.object = object;
      spec.pose = kind;
      spec.seed = opt->seed;
      spec.errors = opt->errors;
      spec.calibration = loaded;
      spec.gripper = gripper;
      spec.beam_size = opt->beam_size;
      spec.physics = !opt->no_physics;
      sim::SimRunOutcome o = sim::run_sim_cycle(spec, log);
      rec.cal = o.calibration;
      rec.cal_source = loaded ? opt->calibration : "calibrated";
      if (o.calibrated && !out.empty()) robot::write_calibration(out / "calibration.json", o.calibration);
      rec.world_from_object = o.world_from_object;
      rec.motion_s = o.motion_s;
      rec.result = std::move(o.result);
      rec.error = o.error;
      if (o.exit_status == kRobot) rec.stop_confirmed = true;  // the simulated arm stops when told
      rec.status = o.exit_status;
      rec.truth_geometric = o.truth_geometric;
      rec.truth_physics = o.truth_physics;
      rec.physics_detail = o.physics_detail;
      rec.failure_stage = o.failure_stage;
      rec.failure_reason = o.failure_reason;
      rec.accuracy = o.accuracy;
      rec.used = rec.cal;
    } else {
      rec.world_from_object = sim::object_pose(object.mesh, kind, opt->seed);
      run_serial(*opt, object, rec.world_from_object, gripper, *loaded, log, rec);
    }
    write_run_outputs(*opt, out, object, rec, log);
    if (folder) folder->commit();
    print_summary(rec, log);
    return rec.status;
  };
}

}  // namespace beamgrasp::app
