#include "robot/cycle/serial_run.hpp"

#include "engine/core/errors.hpp"
#include "kernels/stopwatch.hpp"
#include "robot/motion.hpp"
#include "robot/serial/errors.hpp"
#include "robot/serial/serial_robot.hpp"
#include "robot/sim/devices.hpp"
#include "robot/sim/rig.hpp"
#include "robot/sim/sim_run.hpp"
#include "robot/sim/workcell.hpp"
#include "robot/video_camera.hpp"

namespace beamgrasp::robot {

namespace {

// Sends the laser command to the controller and tells the rendered camera, which draws the line.
class TeeLaser : public Laser {
 public:
  TeeLaser(Laser& a, Laser& b) : a_(a), b_(b) {}
  void set(bool on) override {
    a_.set(on);
    b_.set(on);
  }

 private:
  Laser &a_, &b_;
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
      world = std::make_unique<sim::SimWorld>(built, spec.object.mesh, spec.world_from_object);
      tee = std::make_unique<TeeLaser>(serial_laser, sim_laser);
      laser = tee.get();
      // The rendered camera is posed at the flange the controller reports, on the host's clock.
      sim::CameraMount mount{[this](double t) { return robot.flange_at(t); }, [this] { return since_start.seconds(); },
                             [](double) {}};
      auto rendered = std::make_unique<sim::SimCamera>(*world, mount, sim_laser, render);
      rendered_camera = rendered.get();
      camera = std::move(rendered);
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
  Laser* laser = &serial_laser;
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
  cs.model.beam_size = spec.beam_size;
  register_views_in(cs, spec.register_views);
  cs.extra_views = spec.extra_views;
  cs.extra.choice.max_extra = spec.max_extra_views;
  cs.extra.choice.gain = spec.view_gain;
  cs.pick.width_tolerance_mm = pick_width_tolerance(cs.pick, spec.beam_size);
  if (out.simulated_camera) cs.acquire.sweep_speed_mm_s = kRenderedSweepSpeedMmS;
  try {
    run_cycle(rig, cs, log, out.result, cell.true_mask());
    out.success = out.result.pick.held;
    out.exit_status = out.success ? int(ExitStatus::Ok) : int(ExitStatus::Pipeline);
    if (!out.success) {
      out.failure_stage = out.result.plan.grasps.empty() ? "plan" : "pick";
      out.failure_reason = out.result.pick.reason;
    }
  } catch (const RobotError& e) {
    out.error = e.what();
    out.exit_status = int(ExitStatus::Robot);
    out.failure_stage = "robot";
  } catch (const PipelineError& e) {
    out.error = e.what();
    out.exit_status = int(ExitStatus::Pipeline);
    out.failure_stage = "model";
  }
  if (!out.error.empty()) {
    out.failure_reason = out.error;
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

}  // namespace beamgrasp::robot
