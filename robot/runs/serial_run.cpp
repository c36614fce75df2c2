#include "robot/runs/serial_run.hpp"

#include "base/error.hpp"
#include "base/stopwatch.hpp"
#include "robot/motion.hpp"
#include "robot/serial/robot_error.hpp"
#include "robot/serial/serial_robot.hpp"
#include "robot/sim/devices.hpp"
#include "robot/sim/capture_renderer.hpp"
#include "robot/runs/host_arm.hpp"
#include "robot/runs/sim_run.hpp"
#include "robot/sim/workcell.hpp"
#include "robot/aravis_camera.hpp"
#include "robot/video_camera.hpp"

namespace beamgrasp::robot {

namespace {

// Sends the laser command to the controller and tells the rendered camera, which draws the line.
class TeeLaser : public LineLaser {
 public:
  TeeLaser(LineLaser& a, LineLaser& b) : a_(a), b_(b) {}
  void set(bool on) override {
    a_.set(on);
    b_.set(on);
  }

 private:
  LineLaser &a_, &b_;
};

// A real-time controller behind a rendered camera grabs a frame per render: sweep slower so the
// frames stay about 1 mm apart.
constexpr double kRenderedSweepSpeedMmS = 10.0;

}  // namespace

struct SerialWorkcell::Devices {
  explicit Devices(const SerialRunSpec& spec)
      : built(sim::rig_as_built(sim::default_arm(), true, settings.build_seed)),
        planner(sim::default_arm(), spec.calibration.robot_from_world,
                default_flange_body(spec.calibration.flange_from_camera, built.flange_from_laser,
                                    spec.calibration.flange_from_tool, spec.gripper.max_opening, settings.limits),
                settings.limits),
        driver(open_serial(spec.device, spec.baud), RaplDriver::Options{}),
        robot(driver, planner, spec.gripper.max_opening),
        serial_laser(driver),
        calibration(spec.calibration) {
    if (spec.camera == "sim") {
      sim::RenderSettings render = settings.render;
      render.seed = spec.seed;
      if (spec.board) {
        render.supersample = 3;   // as calibrate_sim_rig renders the board
        render.noise_sigma = 1.0;
        world = std::make_unique<sim::SimWorld>(built, TriangleMesh{}, Pose::Identity(), sim::Checkerboard{});
      } else {
        world = std::make_unique<sim::SimWorld>(built, spec.object.mesh, spec.world_from_object);
      }
      tee = std::make_unique<TeeLaser>(serial_laser, sim_laser);
      laser = tee.get();
      // The rendered camera is posed at the flange the controller reports, on the host's clock.
      sim::CameraMount mount{[this](double t) { return robot.flange_at(t); }, [this] { return since_start.seconds(); },
                             [](double) {}};
      auto rendered = std::make_unique<sim::SimCamera>(*world, mount, sim_laser, render);
      rendered_camera = rendered.get();
      camera = std::move(rendered);
    } else if (spec.camera.rfind("aravis:", 0) == 0) {
      // A GenICam camera, its frames stamped on the host's clock (the controller's reports are too).
      const AravisSettings a = aravis_settings(spec.camera.substr(7), spec.calibration.camera, spec.camera_format, 1.0 / 30.0);
      // The simulated laser only keeps the state (on or off) the frames are taken in.
      tee = std::make_unique<TeeLaser>(serial_laser, sim_laser);
      laser = tee.get();
      camera = std::make_unique<AravisCamera>(a, [this] { return since_start.seconds(); }, [this] { return sim_laser.on(); });
    } else {
      camera = std::make_unique<VideoCamera>(spec.camera);
    }
  }

  sim::WorkcellSettings settings;
  sim::RigAsBuilt built;
  MotionPlanner planner;
  RaplDriver driver;
  SerialRobot robot;
  SerialLaser serial_laser;
  Calibration calibration;
  std::unique_ptr<sim::SimWorld> world;
  sim::SimLaser sim_laser;
  std::unique_ptr<TeeLaser> tee;
  std::unique_ptr<Camera> camera;
  sim::SimCamera* rendered_camera = nullptr;
  LineLaser* laser = &serial_laser;
  Stopwatch since_start;
};

SerialWorkcell::SerialWorkcell(const SerialRunSpec& spec) : d_(std::make_unique<Devices>(spec)) {}
SerialWorkcell::~SerialWorkcell() = default;

Rig SerialWorkcell::rig() { return {d_->robot, *d_->camera, *d_->laser, d_->planner, d_->calibration}; }
Robot& SerialWorkcell::robot() { return d_->robot; }
bool SerialWorkcell::simulated_camera() const { return d_->rendered_camera != nullptr; }

std::function<cv::Mat()> SerialWorkcell::true_mask() const {
  if (!d_->rendered_camera) return {};
  return [camera = d_->rendered_camera] { return camera->last_true_mask(); };
}

RunOutcome run_serial_cycle(const SerialRunSpec& spec, CycleLog& log) {
  const Stopwatch host;
  RunOutcome out;
  out.calibration = spec.calibration;
  out.world_from_object = spec.world_from_object;
  SerialWorkcell cell(spec);
  out.simulated_camera = cell.simulated_camera();
  Rig rig = cell.rig();
  CycleSettings cs;
  cs.gripper = spec.gripper;
  choose_model_in(cs, spec.model);
  look_again_in(cs, spec.look);
  if (out.simulated_camera) cs.acquire.sweep_speed_mm_s = kRenderedSweepSpeedMmS;
  try {
    run_cycle(rig, cs, log, out.result, cell.true_mask());
    out.success = out.result.pick.held;
    if (!out.success)
      out.fail(out.result.plan.grasps.empty() && out.result.fallback_grasps.empty() ? RunStage::Plan : RunStage::Pick,
               out.result.pick.reason, ExitStatus::Pipeline);
  } catch (const RobotError& e) {
    out.stopped(run_stage_of(out.result.stage), e.what(), ExitStatus::Robot);
  } catch (const PipelineError& e) {
    out.stopped(run_stage_of(out.result.stage), e.what(), ExitStatus::Pipeline);
  }
  if (!out.error.empty()) {
    log.event("stopping: " + out.error);
    try {
      out.stop_confirmed = cell.robot().stop();
    } catch (const std::exception& e) {
      out.stop_confirmed = false;
      log.event(std::string("the stop command failed: ") + e.what());
    }
    log.event(stop_words(*out.stop_confirmed));
  }
  out.motion_s = cell.robot().motion_seconds();
  if (!out.result.plan.grasps.empty() || !out.result.fallback_grasps.empty()) {
    const int rank = out.result.pick.held ? out.result.pick.rank : 0;
    out.planned_width = out.result.grasp_at(rank).width;
  }
  if (out.result.model)
    out.accuracy = evaluate_model(out.result.model->beams, out.result.model->combined, out.result.model->mesh,
                                  transformed(spec.object.mesh, spec.world_from_object));
  out.host_ms = host.ms();
  return out;
}

CalibrationOutcome calibrate_over_serial(const SerialRunSpec& spec, const CalibrationPlan& plan, CycleLog& log) {
  SerialWorkcell cell(spec);
  Rig rig = cell.rig();
  try {
    return calibrate(rig, BoardSpec{}, plan, default_flange_from_laser(), log);
  } catch (const RobotError& e) {
    log.event("stopping: " + std::string(e.what()));
    bool confirmed = false;
    try {
      confirmed = cell.robot().stop();
    } catch (const std::exception&) {
    }
    log.event(stop_words(confirmed));
    throw;
  }
}

}  // namespace beamgrasp::robot
