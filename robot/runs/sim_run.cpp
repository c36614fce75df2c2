#include "robot/runs/sim_run.hpp"

#include "base/error.hpp"
#include "base/stopwatch.hpp"
#include "robot/cycle/calibrate_rig.hpp"
#include "robot/serial/robot_error.hpp"
#include "robot/aravis_camera.hpp"
#include "robot/sim/gige_camera.hpp"
#include "robot/sim/physics_hold.hpp"

#include <unistd.h>

namespace beamgrasp::sim {

SimErrors errors_at_level(double level) {
  SimErrors e;
  e.pose_mm = 0.1 * level;
  e.pose_deg = 0.05 * level;
  e.hand_eye_mm = 0.5 * level;
  e.hand_eye_deg = 0.1 * level;
  e.laser_timing_ms = 5.0 * level;
  return e;
}

std::unique_ptr<SimWorkcell> board_workcell(unsigned seed) {
  WorkcellSettings bs;
  bs.render.seed = seed;
  bs.render.supersample = 3;
  bs.render.noise_sigma = 1.0;  // the board poses are taken at rest, with the arm's repeatability
  return std::make_unique<SimWorkcell>(default_arm(), TriangleMesh{}, Pose::Identity(), bs, Checkerboard{});
}

robot::Calibration calibrate_sim_rig(unsigned seed, robot::CycleLog& log) {
  log.event("calibrating: the checkerboard on the table");
  const std::unique_ptr<SimWorkcell> cell = board_workcell(seed);
  SimWorkcell& board = *cell;
  robot::Rig rig = board.rig(board.nominal_calibration());
  robot::CalibrationPlan plan;
  plan.seed = seed;
  return robot::calibrate(rig, robot::BoardSpec{}, plan, board.as_built.flange_from_laser, log).calibration;
}

namespace {

// Calibration: given, or found on the simulated rig with the board on the table. False when it
// failed (the outcome then says why).
bool calibrate_for(const SimRunSpec& spec, robot::CycleLog& log, SimRunOutcome& out) {
  if (spec.calibration) {
    out.calibration = *spec.calibration;
    return true;
  }
  try {
    out.calibration = calibrate_sim_rig(spec.seed, log);
  } catch (const robot::CalibrationError& e) {
    out.stopped(robot::RunStage::Calibrate, e.what(), ExitStatus::Pipeline);
    return false;
  } catch (const robot::RobotError& e) {
    out.stopped(robot::RunStage::Calibrate, e.what(), ExitStatus::Robot);
    out.stop_confirmed = true;  // the simulated arm stops when told
    return false;
  }
  out.calibrated = true;
  return true;
}

// The lift as the physics sees it (the jaws close and lift, no hold or shake): a part that stays
// behind lets the jaws close on, and the cycle's width check after its lift sees that, as it would
// on a real gripper. The hold's verdict (judge_truth) is still the whole test.
void feel_the_lift(SimWorkcell& cell, const SimRunSpec& spec, const Pose& world_from_object) {
  PhysicsHoldSettings lift_only;
  lift_only.hold_s = 0;
  lift_only.shake_s = 0;
  cell.robot.set_lift_judge([&spec, world_from_object, &cell, lift_only](const Pose& world_from_tool) -> std::optional<double> {
    PhysicsHold ph;
    Gripper from_open = spec.gripper;  // the jaws close from the gap they stood at
    from_open.max_opening = cell.robot.last_open_width();
    try {
      ph = judge_hold_with_physics(spec.object, world_from_object, world_from_tool, from_open, lift_only);
    } catch (const PipelineError&) {
      return 0.0;  // MuJoCo refused the model: the jaws stay, and the hold's verdict says so
    }
    if (!ph.touched || !ph.touching_at_end) return std::nullopt;
    return ph.width_mm - ph.width_at_end_mm;
  });
}

// The cycle on the workcell; a robot or pipeline error stops it in the stage it was in.
void run_cycle_on(SimWorkcell& cell, const robot::Calibration& used, const SimRunSpec& spec, robot::CycleLog& log,
                  SimRunOutcome& out) {
  // Through GigE Vision: the renders cross the loopback to an AravisCamera, which the rig uses.
  std::unique_ptr<GigECameraServer> server;
  std::unique_ptr<robot::AravisCamera> gige;
  if (spec.camera == "aravis:fake") {
    server = std::make_unique<GigECameraServer>(cell.camera, "BG" + std::to_string(::getpid() % 1000000));
    const robot::AravisSettings a =
        robot::aravis_settings(server->device(), used.camera, spec.camera_format, cell.camera.frame_period_s());
    gige = std::make_unique<robot::AravisCamera>(a, [&cell] { return cell.robot.now(); },
                                                 [&cell] { return cell.laser.on(); });
    log.event("camera: " + server->name() + " over GigE Vision at " + a.device + ", " + gige->pixel_format());
  }
  robot::Camera& camera = gige ? static_cast<robot::Camera&>(*gige) : cell.camera;
  robot::Rig rig{cell.robot, camera, cell.laser, cell.planner, used};
  robot::CycleSettings cs;
  cs.gripper = spec.gripper;
  robot::choose_model_in(cs, spec.model);
  robot::look_again_in(cs, spec.look);
  cs.plan.pad_seat = spec.pad_seat;
  try {
    robot::run_cycle(rig, cs, log, out.result, [&cell] { return cell.camera.last_true_mask(); });
  } catch (const robot::RobotError& e) {
    out.stopped(robot::run_stage_of(out.result.stage), e.what(), ExitStatus::Robot);
    log.event("stopped: " + out.error);
    out.stop_confirmed = cell.robot.stop();
  } catch (const PipelineError& e) {
    out.stopped(robot::run_stage_of(out.result.stage), e.what(), ExitStatus::Pipeline);
    log.event("stopped: " + out.error);
  }
}

// The cycle says held: what does the truth say, at the jaws' real pose when they closed?
void judge_truth(const SimRunScene& scene, SimRunOutcome& out) {
  const robot::PickResult& pick = out.result.pick;
  out.planned_width = out.result.grasp_at(pick.rank).width;
  out.true_width = scene.cell().robot.last_closing().width;
  const HoldTruth t = judge_last_close(scene);
  out.truth_geometric = t.pad_rays;
  out.truth_physics = t.physics;
  out.physics_detail = t.physics_detail;
  out.judge_ms = t.judge_ms;
  const bool truth = out.truth_physics ? *out.truth_physics : *out.truth_geometric;
  if (truth) {
    out.success = true;
  } else {
    out.fail(robot::RunStage::Truth,
             out.truth_physics ? "the jaws reported a hold, but in the physics simulation " + out.physics_detail
                               : "the jaws reported a hold, but the true object is not held (rays from the pads)",
             ExitStatus::Pipeline);
  }
}

}  // namespace

robot::Calibration with_hand_eye_error(robot::Calibration used, const SimErrors& errors, unsigned seed) {
  if (errors.hand_eye_mm > 0 || errors.hand_eye_deg > 0) {
    std::mt19937 rng(seed * 31u + 7u);
    used.flange_from_camera = used.flange_from_camera * random_pose_error(rng, errors.hand_eye_mm, errors.hand_eye_deg);
  }
  return used;
}

SimRunScene::SimRunScene(const SimRunSpec& spec)
    : spec_(spec), world_from_object_(object_pose(spec.object.mesh, spec.pose, spec.seed)) {
  SimErrors errors = spec.errors;
  errors.seed = spec.seed;
  WorkcellSettings ws;
  ws.gripper = spec.gripper;
  ws.errors = errors;
  ws.render.seed = spec.seed;
  cell_ = std::make_unique<SimWorkcell>(default_arm(), spec.object.mesh, world_from_object_, ws);
  if (spec.physics) feel_the_lift(*cell_, spec_, world_from_object_);
}

HoldTruth judge_last_close(const SimRunScene& scene) {
  const SimWorkcell& cell = scene.cell();
  HoldTruth t;
  t.pad_rays = cell.robot.last_hold().pass();
  const Stopwatch judge;
  if (scene.spec().physics) {
    Gripper from_open = scene.spec().gripper;  // the jaws close from the gap they stood at
    from_open.max_opening = cell.robot.last_open_width();
    const PhysicsHold ph = judge_hold_with_physics(scene.spec().object, scene.world_from_object(),
                                                   cell.robot.last_close_world_from_tool(), from_open,
                                                   PhysicsHoldSettings{});
    t.physics = ph.held;
    t.physics_detail = ph.detail;
  }
  t.judge_ms = judge.ms();
  return t;
}

SimRunOutcome run_sim_cycle(const SimRunSpec& spec, robot::CycleLog& log) {
  const Stopwatch host;
  SimRunOutcome out;
  auto finish = [&] {
    out.host_ms = host.ms();
    return out;
  };
  SimErrors errors = spec.errors;
  errors.seed = spec.seed;
  if (!calibrate_for(spec, log, out)) {
    out.world_from_object = object_pose(spec.object.mesh, spec.pose, spec.seed);
    return finish();
  }
  SimRunScene scene(spec);
  out.world_from_object = scene.world_from_object();
  SimWorkcell& cell = scene.cell();
  run_cycle_on(cell, with_hand_eye_error(out.calibration, errors, spec.seed), spec, log, out);

  out.motion_s = cell.robot.motion_seconds();
  if (out.result.model)
    out.accuracy = evaluate_model(out.result.model->beams, out.result.model->combined, out.result.model->mesh,
                                  cell.world.object_in_world());
  const bool any_grasp = !out.result.plan.grasps.empty() || !out.result.fallback_grasps.empty();
  if (any_grasp) out.planned_width = out.result.grasp_at(0).width;
  for (auto a = out.result.pick.attempts.rbegin(); a != out.result.pick.attempts.rend(); ++a)
    if (a->width_high > 0) {
      out.width_check = robot::RunOutcome::WidthCheck{a->planned_width, a->width_low, a->width_high,
                                                      cell.robot.last_closing().width,
                                                      cell.robot.last_hold().lowest_finger_mm};
      break;
    }
  if (!out.error.empty()) return finish();
  if (!any_grasp) {
    out.fail(robot::RunStage::Plan, out.result.plan.reason, ExitStatus::Pipeline);
    return finish();
  }
  if (!out.result.pick.held) {
    out.fail(robot::RunStage::Pick, out.result.pick.reason, ExitStatus::Pipeline);
    return finish();
  }
  judge_truth(scene, out);
  return finish();
}

}  // namespace beamgrasp::sim
