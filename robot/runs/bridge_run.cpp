#include "robot/runs/bridge_run.hpp"

#include "base/stopwatch.hpp"
#include "robot/aravis_camera.hpp"
#include "robot/bridge/bridge_devices.hpp"
#include "robot/motion.hpp"
#include "robot/serial/robot_error.hpp"
#include "robot/runs/host_arm.hpp"
#include "robot/sim/workcell.hpp"
#include "robot/sim/world.hpp"

namespace beamgrasp::robot {

namespace {

// The bridge's own judge of the hold (a simulator's), recorded beside the cycle's verdict.
void record_verdict(BridgeLink& link, RunOutcome& out, CycleLog& log) {
  std::optional<nlohmann::json> v;
  try {
    v = link.request_optional("verdict");
  } catch (const RobotError& e) {
    log.event(std::string("the bridge's verdict was not read: ") + e.what());
    return;
  }
  if (!v) return;
  if (const auto h = v->find("held"); h != v->end() && h->is_boolean()) out.truth_physics = h->get<bool>();
  if (const auto r = v->find("pad_rays"); r != v->end() && r->is_boolean()) out.truth_geometric = r->get<bool>();
  if (const auto d = v->find("detail"); d != v->end() && d->is_string()) out.physics_detail = printable(d->get<std::string>());
  if (const auto w = v->find("true_width"); w != v->end() && w->is_number()) out.true_width = w->get<double>();
}

}  // namespace

// The devices of one bridge session: the link, the robot (made before the hello, so that whatever
// answers on the link is asked to stop if the session ends in an error), the laser and a camera
// (the bridge's image replies, or a GenICam camera on this host).
struct BridgeDevices {
  BridgeDevices(const std::string& target, const BridgeTimeouts& timeouts, const MotionPlanner& planner,
                const Calibration& cal, const Gripper& gripper, double grip_force_n, const Joints& home, CycleLog& log) {
    log.event("starting the bridge: " + printable(target));
    link = BridgeLink::open(target, timeouts);
    robot = std::make_unique<BridgeRobot>(*link, planner, cal.flange_from_tool, gripper.max_opening, grip_force_n, home);
  }
  // The hello, then the laser and the camera (its frame period is the hello's).
  void start(const Calibration& cal, const Gripper& gripper, const std::string& camera_name,
             const CameraFormat& format, CycleLog& log) {
    hello = say_hello(*link, cal.flange_from_tool, gripper.max_opening);
    log.event("bridge: " + (hello.bridge.empty() ? std::string("(unnamed)") : hello.bridge));
    laser = std::make_unique<BridgeLaser>(*link);
    if (camera_name.rfind("aravis:", 0) == 0) {
      const AravisSettings a = aravis_settings(camera_name.substr(7), cal.camera, format, hello.frame_period_s);
      camera = std::make_unique<AravisCamera>(a, [this] { return robot->state().time_s; },
                                              [this] { return laser->on(); });
    } else {
      camera = std::make_unique<BridgeCamera>(*link, hello.frame_period_s, laser->on());
    }
  }
  std::unique_ptr<BridgeLink> link;
  std::unique_ptr<BridgeRobot> robot;
  BridgeHello hello;
  std::unique_ptr<BridgeLaser> laser;
  std::unique_ptr<Camera> camera;
};

namespace {

// After an error: the stop sent and its confirmation said (nothing to stop before the link opened).
bool stop_after_error(const std::unique_ptr<BridgeDevices>& d, const std::string& error, CycleLog& log) {
  log.event("stopping: " + error);
  const bool confirmed = d && d->robot ? d->robot->stop() : false;
  log.event(stop_words(confirmed));
  return confirmed;
}

}  // namespace

RunOutcome run_bridge_cycle(const BridgeRunSpec& spec, CycleLog& log) {
  const Stopwatch host;
  RunOutcome out;
  out.calibration = spec.calibration;
  out.simulated_camera = false;  // whatever the bridge's camera is, this side has no truth of it
  // The arm model that checks each move before it is sent, as on the serial driver
  // (docs/robot-bridge.md, "The host's checks").
  const HostArm arm(spec.calibration, spec.gripper);
  std::unique_ptr<BridgeDevices> d;
  // Inside the try: a bridge that cannot start, or refuses the hello, ends the run like any other
  // robot error (and is asked to stop).
  try {
    d = std::make_unique<BridgeDevices>(spec.target, spec.timeouts, arm.planner, spec.calibration, spec.gripper,
                                        spec.grip_force_n, arm.home, log);
    d->start(spec.calibration, spec.gripper, spec.camera, spec.camera_format, log);
    Rig rig{*d->robot, *d->camera, *d->laser, arm.planner, spec.calibration};
    CycleSettings cs;
    cs.gripper = spec.gripper;
    choose_model_in(cs, spec.model);
    look_again_in(cs, spec.look);
    run_cycle(rig, cs, log, out.result);
    out.success = out.result.pick.held;
    if (!out.success)
      out.fail(out.result.plan.grasps.empty() && out.result.fallback_grasps.empty() ? RunStage::Plan : RunStage::Pick,
               out.result.pick.reason, ExitStatus::Pipeline);
    else if (d->hello.reports_verdict)
      record_verdict(*d->link, out, log);
  } catch (const RobotError& e) {
    out.stopped(run_stage_of(out.result.stage), e.what(), ExitStatus::Robot);
  } catch (const PipelineError& e) {
    out.stopped(run_stage_of(out.result.stage), e.what(), ExitStatus::Pipeline);
  }
  if (!out.error.empty()) out.stop_confirmed = stop_after_error(d, out.error, log);
  if (d && d->robot) out.motion_s = d->robot->motion_seconds();
  if (!out.result.plan.grasps.empty() || !out.result.fallback_grasps.empty()) {
    const int rank = out.result.pick.held ? out.result.pick.rank : 0;
    out.planned_width = out.result.grasp_at(rank).width;
  }
  out.host_ms = host.ms();
  return out;
}

CalibrationOutcome calibrate_over_bridge(const BridgeCalibrateSpec& spec, CycleLog& log) {
  const HostArm arm(spec.nominal, spec.gripper);
  std::unique_ptr<BridgeDevices> d;
  try {
    d = std::make_unique<BridgeDevices>(spec.target, spec.timeouts, arm.planner, spec.nominal, spec.gripper, 30.0,
                                        arm.home, log);
    d->start(spec.nominal, spec.gripper, spec.camera, spec.camera_format, log);
    Rig rig{*d->robot, *d->camera, *d->laser, arm.planner, spec.nominal};
    return calibrate(rig, BoardSpec{}, spec.plan, default_flange_from_laser(), log);
  } catch (const RobotError& e) {
    stop_after_error(d, e.what(), log);  // the log says whether the stop was confirmed
    throw;
  }
}

}  // namespace beamgrasp::robot
