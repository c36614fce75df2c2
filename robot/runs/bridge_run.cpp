#include "robot/runs/bridge_run.hpp"

#include "base/stopwatch.hpp"
#include "robot/aravis_camera.hpp"
#include "robot/bridge/bridge_devices.hpp"
#include "robot/motion.hpp"
#include "robot/serial/robot_error.hpp"
#include "robot/runs/host_arm.hpp"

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

RunOutcome run_bridge_cycle(const BridgeRunSpec& spec, CycleLog& log) {
  const Stopwatch host;
  RunOutcome out;
  out.calibration = spec.calibration;
  out.simulated_camera = false;  // whatever the bridge's camera is, this side has no truth of it
  // The arm model that checks each move before it is sent, as on the serial driver
  // (docs/robot-bridge.md, "The host's checks").
  const HostArm arm(spec.calibration, spec.gripper);
  const MotionPlanner& planner = arm.planner;
  std::unique_ptr<BridgeLink> link;
  std::unique_ptr<BridgeRobot> robot;
  try {
    log.event("starting the bridge: " + printable(spec.target));
    link = BridgeLink::open(spec.target, spec.timeouts);
    // Before the hello: whatever answers on the link is asked to stop if the run ends in an error.
    robot = std::make_unique<BridgeRobot>(*link, planner, spec.calibration.flange_from_tool, spec.gripper.max_opening,
                                          spec.grip_force_n, arm.home);
    const BridgeHello hello = say_hello(*link, spec.calibration.flange_from_tool, spec.gripper.max_opening);
    log.event("bridge: " + (hello.bridge.empty() ? std::string("(unnamed)") : hello.bridge));
    BridgeLaser laser(*link);
    std::unique_ptr<Camera> camera;
    if (spec.camera.rfind("aravis:", 0) == 0) {
      AravisSettings a;
      a.device = spec.camera.substr(7);
      a.width = spec.calibration.camera.width;
      a.height = spec.calibration.camera.height;
      a.frame_period_s = hello.frame_period_s;
      camera = std::make_unique<AravisCamera>(a, [&robot] { return robot->state().time_s; },
                                              [&laser] { return laser.on(); });
    } else {
      camera = std::make_unique<BridgeCamera>(*link, hello.frame_period_s, laser.on());
    }
    Rig rig{*robot, *camera, laser, planner, spec.calibration};
    CycleSettings cs;
    cs.gripper = spec.gripper;
    choose_model_in(cs, spec.model);
    look_again_in(cs, spec.look);
    run_cycle(rig, cs, log, out.result);
    out.success = out.result.pick.held;
    if (!out.success)
      out.fail(out.result.plan.grasps.empty() && out.result.fallback_grasps.empty() ? RunStage::Plan : RunStage::Pick,
               out.result.pick.reason, ExitStatus::Pipeline);
    else if (hello.reports_verdict)
      record_verdict(*link, out, log);
  } catch (const RobotError& e) {
    out.error = e.what();
    out.fail(run_stage_of(out.result.stage), e.what(), ExitStatus::Robot);
  } catch (const PipelineError& e) {
    out.error = e.what();
    out.fail(run_stage_of(out.result.stage), e.what(), ExitStatus::Pipeline);
  }
  if (!out.error.empty()) {
    log.event("stopping: " + out.error);
    out.stop_confirmed = robot ? robot->stop() : false;
    log.event(stop_words(*out.stop_confirmed));
  }
  if (robot) out.motion_s = robot->motion_seconds();
  if (!out.result.plan.grasps.empty() || !out.result.fallback_grasps.empty()) {
    const int rank = out.result.pick.held ? out.result.pick.rank : 0;
    out.planned_width = out.result.grasp_at(rank).width;
  }
  out.host_ms = host.ms();
  return out;
}

}  // namespace beamgrasp::robot
