#include "robot/sim/sim_run.hpp"

#include "engine/core/errors.hpp"
#include "kernels/stopwatch.hpp"
#include "robot/cycle/calibrate.hpp"
#include "robot/serial/errors.hpp"
#include "robot/sim/physics_hold.hpp"

namespace beamgrasp::sim {

const robot::ArmKinematics& default_arm() {
  static const robot::ArmKinematics arm(robot::default_arm_urdf(), "base", "flange");
  return arm;
}

SimErrors errors_at_level(double level) {
  SimErrors e;
  e.pose_mm = 0.1 * level;
  e.pose_deg = 0.05 * level;
  e.hand_eye_mm = 0.5 * level;
  e.hand_eye_deg = 0.1 * level;
  e.laser_timing_ms = 5.0 * level;
  return e;
}

namespace {

// The stage a robot error stopped, from the command it names.
std::string stage_of_command(const std::string& command) {
  if (command.rfind("calibration", 0) == 0) return "calibrate";
  for (const char* pick : {"approach", "grasp", "lift", "retreat", "GRIP", "OPEN"})
    if (command.rfind(pick, 0) == 0) return "pick";
  return "acquire";
}

}  // namespace

robot::Calibration calibrate_sim_rig(unsigned seed, robot::CycleLog& log) {
  log.event("calibrating: the checkerboard on the table");
  WorkcellSettings bs;
  bs.render.seed = seed;
  bs.render.supersample = 3;
  bs.render.noise_sigma = 1.0;  // the board poses are taken at rest, with the arm's repeatability
  SimWorkcell board(default_arm(), {}, Pose::Identity(), bs, Checkerboard{});
  robot::Rig rig = board.rig(board.nominal_calibration());
  robot::CalibrationPlan plan;
  plan.seed = seed;
  return robot::calibrate(rig, robot::BoardSpec{}, plan, board.as_built.flange_from_laser, log).calibration;
}

SimRunOutcome run_sim_cycle(const SimRunSpec& spec, robot::CycleLog& log) {
  const Stopwatch host;
  SimRunOutcome out;
  out.world_from_object = object_pose(spec.object.mesh, spec.pose, spec.seed);
  SimErrors errors = spec.errors;
  errors.seed = spec.seed;
  WorkcellSettings ws;
  ws.gripper = spec.gripper;
  ws.errors = errors;
  ws.render.seed = spec.seed;
  auto finish = [&] {
    out.host_ms = host.ms();
    return out;
  };

  // Calibration: given, or found on the simulated rig with the board on the table.
  if (spec.calibration) {
    out.calibration = *spec.calibration;
  } else {
    try {
      out.calibration = calibrate_sim_rig(spec.seed, log);
    } catch (const robot::CalibrationError& e) {
      out.failure_stage = "calibrate";
      out.failure_reason = out.error = e.what();
      out.exit_status = 3;
      return finish();
    } catch (const robot::RobotError& e) {
      out.failure_stage = "calibrate";
      out.failure_reason = out.error = e.what();
      out.exit_status = 5;
      out.stop_confirmed = true;  // the simulated arm stops when told
      return finish();
    }
    out.calibrated = true;
  }
  robot::Calibration used = out.calibration;
  if (errors.hand_eye_mm > 0 || errors.hand_eye_deg > 0) {
    std::mt19937 rng(spec.seed * 31u + 7u);
    used.flange_from_camera = used.flange_from_camera * random_pose_error(rng, errors.hand_eye_mm, errors.hand_eye_deg);
  }

  SimWorkcell cell(default_arm(), spec.object.mesh, out.world_from_object, ws);
  if (spec.physics) {
    // The lift as the physics sees it (the jaws close and lift, no hold or shake): a part that
    // stays behind lets the jaws close on, and the cycle's width check after its lift sees that,
    // as it would on a real gripper. The hold's verdict below is still the whole test.
    PhysicsHoldSettings lift_only;
    lift_only.hold_s = 0;
    lift_only.shake_s = 0;
    cell.robot.set_lift_judge([&spec, &out, &cell, lift_only](const Pose& world_from_tool) -> std::optional<double> {
      PhysicsHold ph;
      Gripper from_open = spec.gripper;  // the jaws close from the gap they stood at
      from_open.max_opening = cell.robot.last_open_width();
      try {
        ph = judge_hold_with_physics(spec.object, out.world_from_object, world_from_tool, from_open, lift_only);
      } catch (const PipelineError&) {
        return 0.0;  // MuJoCo refused the model: the jaws stay, and the hold's verdict below says so
      }
      if (!ph.touched || !ph.touching_at_end) return std::nullopt;
      return ph.width_mm - ph.width_at_end_mm;
    });
  }
  robot::Rig rig = cell.rig(used);
  robot::CycleSettings cs;
  cs.gripper = spec.gripper;
  cs.model.beam_size = spec.beam_size;
  cs.model.carve.method = spec.carve;
  cs.model.silhouette_vertices = spec.silhouette_vertices;
  robot::register_views_in(cs, spec.register_views);
  if (spec.silhouette_margin_px) {
    // With auto, the margin of the views left as the arm placed them; registered ones carve as found.
    if (spec.register_views == robot::RegisterViews::Auto)
      cs.model.registration.refused_margin_px = *spec.silhouette_margin_px;
    else
      cs.model.silhouettes.margin_px = *spec.silhouette_margin_px;
  }
  cs.extra_views = spec.extra_views;
  cs.extra.choice.max_extra = spec.max_extra_views;
  cs.extra.choice.gain = spec.view_gain;
  cs.extra.observed_weight = spec.observed_weight;
  cs.plan.pad_seat = spec.pad_seat;
  // The model's stated error: a beam, plus what calibration and the arm add at the grasp.
  cs.pick.width_tolerance_mm = robot::pick_width_tolerance(cs.pick, spec.beam_size);
  try {
    robot::run_cycle(rig, cs, log, out.result, [&cell] { return cell.camera.last_true_mask(); });
  } catch (const robot::RobotError& e) {
    out.error = e.what();
    out.exit_status = 5;
    out.failure_stage = stage_of_command(e.command());
    out.failure_reason = e.what();
    log.event("stopped: " + out.error);
    out.stop_confirmed = cell.robot.stop();
  } catch (const PipelineError& e) {
    out.error = e.what();
    out.exit_status = 3;
    out.failure_stage = out.result.model ? "plan" : "model";
    out.failure_reason = e.what();
    log.event("stopped: " + out.error);
  }
  out.motion_s = cell.robot.motion_seconds();
  if (out.result.model)
    out.accuracy = evaluate_model(out.result.model->beams, out.result.model->combined, out.result.model->mesh,
                                  cell.world.object_in_world());
  const bool any_grasp = !out.result.plan.grasps.empty() || !out.result.fallback_grasps.empty();
  if (any_grasp) out.planned_width = out.result.grasp_at(0).width;
  if (!out.error.empty()) return finish();

  const robot::PickResult& pick = out.result.pick;
  if (!any_grasp) {
    out.failure_stage = "plan";
    out.failure_reason = out.result.plan.reason;
    out.exit_status = 3;
    return finish();
  }
  if (!pick.held) {
    out.failure_stage = "pick";
    out.failure_reason = pick.reason;
    out.exit_status = 3;
    return finish();
  }
  // The cycle says held: what does the truth say, at the jaws' real pose when they closed?
  out.planned_width = out.result.grasp_at(pick.rank).width;
  out.true_width = cell.robot.last_closing().width;
  out.truth_geometric = cell.robot.last_hold().pass();
  const Stopwatch judge;
  if (spec.physics) {
    Gripper from_open = spec.gripper;  // the jaws close from the gap they stood at
    from_open.max_opening = cell.robot.last_open_width();
    const PhysicsHold ph = judge_hold_with_physics(spec.object, out.world_from_object,
                                                   cell.robot.last_close_world_from_tool(), from_open,
                                                   PhysicsHoldSettings{});
    out.truth_physics = ph.held;
    out.physics_detail = ph.detail;
  }
  out.judge_ms = judge.ms();
  const bool truth = out.truth_physics ? *out.truth_physics : *out.truth_geometric;
  if (truth) {
    out.success = true;
  } else {
    out.failure_stage = "truth";
    out.failure_reason = out.truth_physics ? "the jaws reported a hold, but in the physics simulation " + out.physics_detail
                                           : "the jaws reported a hold, but the true object is not held (rays from the pads)";
    out.exit_status = 3;
  }
  return finish();
}

}  // namespace beamgrasp::sim
