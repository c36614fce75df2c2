// `beamgrasp run`: the whole cycle (calibrate or load a calibration, acquire, model, plan, pick)
// on the simulated workcell or on a controller over a serial line, with progress by stage, each
// stage's time, and whether the pick held. `--out DIR` keeps capture/, grasp.json and run.json.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "engine/errors.hpp"
#include "engine/evaluate.hpp"
#include "io/capture_io.hpp"
#include "io/grasp_io.hpp"
#include "io/json_fields.hpp"
#include "io/mesh_io.hpp"
#include "robot/cycle/calibrate.hpp"
#include "robot/cycle/run_cycle.hpp"
#include "robot/serial/errors.hpp"
#include "robot/serial/serial_robot.hpp"
#include "robot/sim/objects.hpp"
#include "robot/sim/rig.hpp"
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

struct Devices {
  std::unique_ptr<sim::SimWorkcell> cell;              // sim
  std::unique_ptr<robot::MotionPlanner> planner;       // serial
  std::unique_ptr<robot::RaplDriver> driver;
  std::unique_ptr<robot::SerialRobot> serial;
  std::unique_ptr<robot::SerialLaser> serial_laser;
  std::unique_ptr<sim::SimLaser> sim_laser;
  std::unique_ptr<TeeLaser> tee;
  std::unique_ptr<sim::SimWorld> world;
  std::unique_ptr<robot::Camera> camera;
  robot::Robot* robot = nullptr;
  robot::Laser* laser = nullptr;
  robot::Camera* cam = nullptr;
  const robot::MotionPlanner* plan = nullptr;
  std::function<cv::Mat()> true_mask;
  std::function<bool()> truth_hold;                    // sim: the last close held on the true object
};

json errors_json(const sim::SimErrors& e) {
  return {{"robot_pose_mm", e.pose_mm}, {"robot_pose_deg", e.pose_deg}, {"hand_eye_mm", e.hand_eye_mm},
          {"hand_eye_deg", e.hand_eye_deg}, {"laser_timing_ms", e.laser_timing_ms}, {"seed", e.seed}};
}

json calibration_json(const robot::Calibration& c, const std::string& source) {
  return {{"source", source}, {"reprojection_px", c.reprojection_px}, {"laser_plane_rms_mm", c.laser_plane_rms_mm},
          {"images", c.images}};
}

}  // namespace

std::function<int()> add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand(
      "run", "The whole cycle: calibrate (or --calibration), acquire, model, plan and pick, with each stage's time. "
             "Exits 0 when the pick held, 3 when it did not (or nothing was found), 5 when the robot refused or "
             "faulted (motion stopped; the capture and log so far are kept).");
  sub->add_option("--robot", opt->robot, "sim, or serial:DEVICE (a controller or the emulator's pseudo-terminal)");
  sub->add_option("--object", opt->object, "hexnut, bracket, or a mesh file (PLY, STL, OBJ; mm): the scene on the table");
  sub->add_option("--pose", opt->pose, "flat, tilted or random")->check(CLI::IsMember({"flat", "tilted", "random"}));
  sub->add_option("--seed", opt->seed, "Seed of the random pose, the sensor noise and the simulated errors");
  sub->add_option("--out", opt->out, "Keep the run: DIR/capture/, DIR/grasp.json, DIR/run.json, DIR/calibration.json");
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
  sub->add_option("--laser-timing-ms", opt->errors.laser_timing_ms, "sim: laser frames exposed this late after their stamp")
      ->check(CLI::Range(-200.0, 200.0));
  return [opt]() {
    using Clock = std::chrono::steady_clock;
    const auto t_start = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t_start).count(); };
    robot::CycleLog log;
    log.progress = [&](const std::string& line) { std::printf("[%6.1f s] %s\n", elapsed(), line.c_str()); std::fflush(stdout); };

    const TriangleMesh mesh = sim::named_object(opt->object);
    const sim::PoseKind kind = sim::pose_kind(opt->pose);
    const Pose world_from_object = sim::object_pose(mesh, kind, opt->seed);
    opt->errors.seed = opt->seed;
    const bool serial = opt->robot.rfind("serial:", 0) == 0;
    if (!serial && opt->robot != "sim") throw CLI::ValidationError("--robot", "expected sim or serial:DEVICE, got '" + opt->robot + "'");
    if (serial && opt->calibration.empty())
      throw CLI::ValidationError("--calibration", "a serial run needs a calibration file (beamgrasp calibrate writes one)");
    const fs::path out = opt->out;
    if (!out.empty()) fs::create_directories(out);

    const robot::ArmKinematics arm(robot::default_arm_urdf(), "base", "flange");
    sim::WorkcellSettings ws;
    if (!opt->gripper.empty()) ws.gripper = io::read_gripper(opt->gripper);
    ws.errors = opt->errors;
    ws.render.seed = opt->seed;

    // Calibration: loaded, or found on the simulated rig with the board on the table.
    robot::Calibration cal;
    std::string cal_source = opt->calibration;
    if (!opt->calibration.empty()) {
      cal = robot::read_calibration(opt->calibration);
    } else {
      log.event("calibrating: the checkerboard on the table");
      sim::WorkcellSettings bs = ws;
      bs.errors = {};  // the board poses are taken at rest, with the arm's repeatability
      bs.render.supersample = 3;
      bs.render.noise_sigma = 1.0;
      sim::SimWorkcell board(arm, {}, Pose::Identity(), bs, sim::Checkerboard{});
      robot::Rig rig = board.rig(board.nominal_calibration());
      cal = robot::calibrate(rig, robot::BoardSpec{}, robot::CalibrationPlan{}, board.as_built.flange_from_laser, log)
                .calibration;
      cal_source = "calibrated";
      if (!out.empty()) robot::write_calibration(out / "calibration.json", cal);
    }
    robot::Calibration used = cal;
    if (opt->errors.hand_eye_mm > 0 || opt->errors.hand_eye_deg > 0) {
      std::mt19937 rng(opt->seed * 31u + 7u);
      used.flange_from_camera = used.flange_from_camera * sim::random_pose_error(rng, opt->errors.hand_eye_mm, opt->errors.hand_eye_deg);
    }

    Devices d;
    if (!serial) {
      d.cell = std::make_unique<sim::SimWorkcell>(arm, mesh, world_from_object, ws);
      d.robot = &d.cell->robot;
      d.laser = &d.cell->laser;
      d.cam = &d.cell->camera;
      d.plan = &d.cell->planner;
      d.true_mask = [&d] { return d.cell->camera.last_true_mask(); };
      d.truth_hold = [&d] { return d.cell->robot.last_hold().pass(); };
    } else {
      const sim::RigAsBuilt built = sim::rig_as_built(arm, true, ws.build_seed);
      d.planner = std::make_unique<robot::MotionPlanner>(
          arm, used.robot_from_world,
          robot::default_flange_body(used.flange_from_camera, built.flange_from_laser, used.flange_from_tool,
                                     ws.gripper.max_opening, ws.limits),
          ws.limits);
      d.plan = d.planner.get();
      d.driver = std::make_unique<robot::RaplDriver>(robot::open_serial(opt->robot.substr(7), opt->baud),
                                                     robot::RaplDriver::Options{});
      d.serial = std::make_unique<robot::SerialRobot>(*d.driver, *d.planner, ws.gripper.max_opening);
      d.serial_laser = std::make_unique<robot::SerialLaser>(*d.driver);
      d.robot = d.serial.get();
      if (opt->camera == "sim") {
        d.world = std::make_unique<sim::SimWorld>(built, mesh, world_from_object);
        d.sim_laser = std::make_unique<sim::SimLaser>();
        d.tee = std::make_unique<TeeLaser>(*d.serial_laser, *d.sim_laser);
        d.laser = d.tee.get();
        auto* robot = d.serial.get();
        const auto t0 = Clock::now();
        sim::CameraMount mount{[robot](double t) { return robot->flange_at(t); },
                               [t0] { return std::chrono::duration<double>(Clock::now() - t0).count(); },
                               [](double) {}};
        d.camera = std::make_unique<sim::SimCamera>(*d.world, mount, *d.sim_laser, ws.render);
        auto* sc = static_cast<sim::SimCamera*>(d.camera.get());
        d.true_mask = [sc] { return sc->last_true_mask(); };
      } else {
        d.laser = d.serial_laser.get();
        d.camera = std::make_unique<robot::VideoCamera>(opt->camera);
      }
      d.cam = d.camera.get();
    }
    robot::Rig rig{*d.robot, *d.cam, *d.laser, *d.plan, used};
    robot::CycleSettings cs;
    cs.gripper = ws.gripper;
    cs.model.beam_size = opt->beam_size;
    // A rendered camera behind a real-time controller grabs a frame per render: sweep slower so the
    // frames stay about 1 mm apart.
    if (serial && opt->camera == "sim") cs.acquire.sweep_speed_mm_s = 10.0;
    robot::CycleResult result;
    std::string error;
    int status = kOk;
    try {
      robot::run_cycle(rig, cs, log, result, d.true_mask);
      status = result.pick.held ? kOk : kPipeline;
    } catch (const robot::RobotError& e) {
      error = e.what();
      status = kRobot;
    } catch (const PipelineError& e) {
      error = e.what();
      status = kPipeline;
    }
    if (!error.empty()) {
      log.event("stopped: " + error);
      try {
        d.robot->stop();
      } catch (const std::exception& e) {
        log.event(std::string("the stop command failed too: ") + e.what());
      }
    }

    // Report.
    const double motion_s = d.robot->motion_seconds();
    double compute_ms = 0;
    json stages = json::array();
    for (const auto& st : log.stages) {
      stages.push_back({{"name", st.name}, {"wall_ms", st.wall_ms}, {"motion_s", st.motion_s}});
      compute_ms += st.wall_ms;
    }
    json run;
    run["format"] = "run/1";
    run["robot"] = opt->robot;
    run["object"] = opt->object;
    run["pose"] = opt->pose;
    run["seed"] = opt->seed;
    run["errors"] = errors_json(opt->errors);
    run["calibration"] = calibration_json(cal, cal_source);
    run["stages"] = stages;
    run["motion_s"] = motion_s;
    run["wall_ms"] = compute_ms;
    run["events"] = log.events;
    run["status"] = status == kOk ? "held" : !error.empty() ? "stopped" : "not held";
    if (!error.empty()) run["error"] = error;
    json pick = {{"held", result.pick.held}, {"rank", result.pick.rank}, {"reason", result.pick.reason}};
    json attempts = json::array();
    for (const auto& a : result.pick.attempts)
      attempts.push_back({{"rank", a.rank}, {"jaws_flipped", a.flipped}, {"outcome", a.outcome},
                          {"planned_width", a.planned_width}, {"measured_width", a.measured_width}});
    pick["attempts"] = attempts;
    if (d.truth_hold && !result.pick.attempts.empty()) pick["held_on_truth"] = d.truth_hold();
    run["pick"] = pick;
    const TriangleMesh truth_in_world = transformed(mesh, world_from_object);
    if (result.model) {
      const ModelAccuracy acc = evaluate_model(result.model->beams, result.model->combined, result.model->mesh, truth_in_world);
      run["model"] = {{"triangles", result.model->mesh.triangles.size()}, {"combined_iou", acc.iou},
                      {"missed_fraction", acc.missed_fraction}, {"top_rms_mm", acc.top_rms}};
    }
    if (!out.empty()) {
      Capture& c = result.acquisition.capture;
      if (!c.views.empty()) {
        if (!serial || opt->camera == "sim") {
          c.truth = Truth{"truth/object.ply", world_from_object};
          sim::SimCapture sc{c, mesh, result.acquisition.true_masks};
          sim::write_sim_capture(sc, out / "capture");
        } else {
          io::write_capture(c, out / "capture");
        }
      }
      if (result.model) {
        io::GraspFileInputs gi;
        gi.plan = &result.plan;
        gi.gripper = cs.gripper;
        gi.settings = cs.plan;
        gi.robot_from_world = used.robot_from_world;
        gi.timings_ms = {{"silhouettes", result.model->ms.silhouettes}, {"carve", result.model->ms.carve},
                         {"laser", result.model->ms.laser}, {"combine", result.model->ms.combine + result.model->ms.mesh}};
        io::write_grasp_file(out / "grasp.json", gi);
        io::write_ply(out / "model.ply", result.model->mesh);
      }
      io::write_text_atomically((out / "run.json").string(), run.dump(2) + "\n");
    }
    std::printf("stages:\n");
    for (const auto& st : log.stages) std::printf("  %-20s host %9.1f ms   robot %6.1f s\n", st.name.c_str(), st.wall_ms, st.motion_s);
    std::printf("cycle: robot %.1f s (paper: ~48 s for a whole experiment), host %.0f ms; pick %s%s\n", motion_s,
                compute_ms, result.pick.held ? "HELD" : "NOT HELD",
                pick.contains("held_on_truth") ? (pick["held_on_truth"].get<bool>() ? " (held on the true object)"
                                                                                  : " (the true object is NOT held)")
                                               : "");
    if (!error.empty()) std::fprintf(stderr, "error: %s\n", error.c_str());
    else if (!result.pick.held) std::fprintf(stderr, "pick failed: %s\n", result.pick.reason.c_str());
    return status;
  };
}

}  // namespace beamgrasp::app
