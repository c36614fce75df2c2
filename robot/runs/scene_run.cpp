#include "robot/runs/scene_run.hpp"

#include <algorithm>
#include <cstdio>

#include "base/error.hpp"
#include "base/stopwatch.hpp"
#include "robot/cycle/calibrate_rig.hpp"
#include "robot/serial/robot_error.hpp"
#include "robot/sim/physics_hold.hpp"

namespace beamgrasp::sim {

namespace {

std::vector<PhysicsBody> bodies_of(const std::vector<PlacedObject>& on_table) {
  std::vector<PhysicsBody> b;
  for (const PlacedObject& p : on_table) b.push_back({&p.object, p.world_from_object});
  return b;
}

// The lift as the physics sees it, with every object on the table (robot/runs/sim_run.cpp's
// feel_the_lift for one).
void feel_the_lift(SimWorkcell& cell, const Gripper& gripper, const std::vector<PlacedObject>& on_table) {
  PhysicsHoldSettings lift_only;
  lift_only.hold_s = 0;
  lift_only.shake_s = 0;
  cell.robot.set_lift_judge([&cell, gripper, &on_table, lift_only](const Pose& world_from_tool) -> std::optional<double> {
    Gripper from_open = gripper;
    from_open.max_opening = cell.robot.last_open_width();
    SceneHold h;
    try {
      h = judge_scene_hold_with_physics(bodies_of(on_table), world_from_tool, from_open, lift_only);
    } catch (const PipelineError&) {
      return 0.0;
    }
    if (!h.hold.touched || !h.hold.touching_at_end) return std::nullopt;
    return h.hold.width_mm - h.hold.width_at_end_mm;
  });
}

// The true object nearest the jaws' tip (the ray judge's answer to "which one").
int nearest_object(const std::vector<PlacedObject>& on_table, const Pose& world_from_tool) {
  int best = -1;
  double best_d = 1e30;
  const Eigen::Vector3d tip = world_from_tool.topRightCorner<3, 1>();
  for (size_t k = 0; k < on_table.size(); ++k) {
    Eigen::Vector3d lo, hi;
    mesh_bounds(transformed(on_table[k].object.mesh, on_table[k].world_from_object), lo, hi);
    const double d = (tip - tip.cwiseMax(lo).cwiseMin(hi)).norm();
    if (d < best_d) best_d = d, best = int(k);
  }
  return best;
}

// Off the table: beyond the disc by more than a hand's width, or fallen below the table top.
bool off_the_table(const Pose& world_from_object, const SceneLayoutSettings& layout) {
  const Eigen::Vector3d c = world_from_object.topRightCorner<3, 1>();
  return (c.head<2>() - layout.centre).norm() > layout.disc_mm / 2 + 60.0 || c.z() < -20.0;
}

}  // namespace

SceneRunOutcome run_sim_scene(const SceneRunSpec& spec, robot::CycleLog& log) {
  const Stopwatch host;
  SceneRunOutcome out;
  out.layout = lay_out_scene(spec.objects, spec.seed, spec.layout);
  log.event("scene: " + std::to_string(spec.objects.size()) + " objects laid out in a " +
            std::to_string(int(spec.layout.disc_mm)) + " mm disc and settled");
  auto finish = [&] {
    out.host_ms = host.ms();
    return out;
  };
  if (spec.calibration) {
    out.calibration = *spec.calibration;
  } else {
    try {
      out.calibration = calibrate_sim_rig(spec.seed, log);
      out.calibrated = true;
    } catch (const robot::CalibrationError& e) {
      out.error = e.what();
      out.reason = std::string("calibration: ") + e.what();
      out.exit_status = ExitStatus::Pipeline;
      return finish();
    }
  }

  std::vector<int> table(spec.objects.size());  // the true objects on the table, by index
  for (size_t k = 0; k < table.size(); ++k) table[k] = int(k);
  std::vector<Pose> poses;
  for (const PlacedObject& p : out.layout) poses.push_back(p.world_from_object);
  robot::CycleSettings cycle;
  cycle.gripper = spec.gripper;
  robot::choose_model_in(cycle, spec.model);
  const robot::SceneCycleSettings settings = robot::scene_cycle_settings(cycle, spec.layout.disc_mm, spec.layout.centre);
  const int most = int(spec.objects.size()) + 2;
  int fruitless = 0;  // attempts in a row that planned nothing
  for (int attempt = 0; attempt < most; ++attempt) {
    std::vector<PlacedObject> on_table;
    for (int k : table) on_table.push_back({spec.objects[size_t(k)], poses[size_t(k)]});
    const unsigned seed = spec.seed * 101u + unsigned(attempt);
    SimErrors errors = spec.errors;
    errors.seed = seed;
    WorkcellSettings ws;
    ws.gripper = spec.gripper;
    ws.errors = errors;
    ws.render.seed = seed;
    SimWorkcell cell(default_arm(), scene_mesh(on_table), Pose::Identity(), ws);
    if (spec.physics) feel_the_lift(cell, spec.gripper, on_table);
    robot::Rig rig = cell.rig(with_hand_eye_error(out.calibration, errors, seed));
    log.event("attempt " + std::to_string(attempt + 1) + ": " + std::to_string(on_table.size()) + " objects on the table");

    SceneAttemptRecord rec;
    rec.on_table = table;
    for (int k : table) rec.poses.push_back(poses[size_t(k)]);
    const Stopwatch attempt_host;
    const size_t stages_before = log.stages.size();
    try {
      robot::run_scene_attempt(rig, settings, log, rec.cycle, [&cell] { return cell.camera.last_true_mask(); });
    } catch (const robot::RobotError& e) {
      out.error = e.what();
      rec.verdict = "stopped";
      rec.reason = e.what();
      cell.robot.stop();
      out.exit_status = ExitStatus::Robot;
      out.attempts.push_back(std::move(rec));
      break;
    } catch (const PipelineError& e) {
      rec.verdict = "stopped";
      rec.reason = e.what();
    }
    rec.host_ms = attempt_host.ms();
    rec.motion_s = cell.robot.motion_seconds();
    out.motion_s += rec.motion_s;
    if (rec.cycle.table_empty) break;  // nothing seen: the loop is done (cleared or not, said below)

    const robot::PickResult& pick = rec.cycle.cycle.pick;
    if (!pick.attempts.empty()) {
      rec.planned_width = pick.attempts.back().planned_width;
      rec.true_width = cell.robot.last_closing().width;
    }
    if (rec.verdict.empty() && rec.cycle.scene.ranked.empty()) {
      rec.verdict = "no grasp";
      rec.reason = rec.cycle.scene.reason;
    } else if (rec.verdict.empty() && !pick.held) {
      rec.verdict = "missed";
      rec.reason = pick.reason;
    } else if (rec.verdict.empty()) {
      // The cycle says held: which object, and does the truth agree?
      std::vector<Pose> end;
      if (spec.physics) {
        Gripper from_open = spec.gripper;
        from_open.max_opening = cell.robot.last_open_width();
        const SceneHold h = judge_scene_hold_with_physics(bodies_of(on_table), cell.robot.last_close_world_from_tool(),
                                                          from_open, PhysicsHoldSettings{});
        const int body = h.held >= 0 ? h.held : h.touched.empty() ? -1 : h.touched.front();
        rec.true_object = body >= 0 ? table[size_t(body)] : -1;
        rec.held = h.held >= 0;
        rec.reason = "physics: " + h.hold.detail;
        end = h.end_poses;
      } else {
        const int body = nearest_object(on_table, cell.robot.last_close_world_from_tool());
        rec.true_object = body >= 0 ? table[size_t(body)] : -1;
        rec.held = cell.robot.last_hold().pass();
        rec.reason = rec.held ? "pad rays: both jaws on the object, force closure" : "pad rays: not held";
        for (const PlacedObject& p : on_table) end.push_back(p.world_from_object);
      }
      rec.verdict = rec.held ? "held" : "dropped";
      // The table as the pick left it: the held object gone, the others where the physics put
      // them, settled.
      std::vector<int> still;
      std::vector<PlacedObject> rest;
      for (size_t b = 0; b < on_table.size(); ++b) {
        const int k = table[b];
        if (rec.held && k == rec.true_object) continue;
        poses[size_t(k)] = end[b];
        still.push_back(k);
        rest.push_back({spec.objects[size_t(k)], end[b]});
      }
      if (spec.physics && !rest.empty()) {
        const std::vector<Pose> settled = settle_with_physics(bodies_of(rest));
        for (size_t b = 0; b < rest.size(); ++b) poses[size_t(still[b])] = settled[b];
      }
      table.clear();
      for (int k : still) {
        if (off_the_table(poses[size_t(k)], spec.layout)) {
          rec.knocked_off.push_back(k);
          out.knocked_off.push_back(k);
        } else {
          table.push_back(k);
        }
      }
      if (rec.held) ++out.picked;
    }
    if (rec.cycle.cycle.model) {
      const ModelTimings& ms = rec.cycle.cycle.model->ms;
      rec.model_ms = ms.silhouettes + ms.carve + ms.laser + ms.combine + ms.mesh;
    }
    // The host's modelling and planning as the cycle timed them (robot/cycle/scene_cycle.cpp's
    // stages, the aimed sweeps' second model and plan included; no rendering, no motion).
    for (size_t k = stages_before; k < log.stages.size(); ++k) {
      const std::string& name = log.stages[k].name;
      if (name.rfind("model", 0) == 0) rec.model_wall_ms += log.stages[k].wall_ms;
      if (name.rfind("plan among neighbours", 0) == 0) rec.plan_ms += log.stages[k].wall_ms;
    }
    if (!spec.keep_captures) {
      rec.cycle.cycle.acquisition = robot::Acquisition{};
      rec.cycle.cycle.model.reset();
    }
    fruitless = rec.verdict == "no grasp" ? fruitless + 1 : 0;
    log.event("attempt " + std::to_string(attempt + 1) + ": " + rec.verdict +
              (rec.true_object >= 0 ? " (" + spec.objects[size_t(rec.true_object)].name + ")" : std::string()) + ": " +
              rec.reason);
    out.attempts.push_back(std::move(rec));
    if (fruitless >= 2) break;  // seen twice with nothing to take: a third look sees the same
  }
  out.left = table;
  out.cleared = out.error.empty() && table.empty() && out.knocked_off.empty() && out.picked == int(spec.objects.size());
  if (!out.cleared && out.reason.empty()) {
    char b[200];
    std::snprintf(b, sizeof b, "%d of %zu objects delivered, %zu left on the table, %zu pushed off it", out.picked,
                  spec.objects.size(), table.size(), out.knocked_off.size());
    out.reason = b;
    if (!out.error.empty()) out.reason += "; stopped: " + out.error;
  }
  if (out.exit_status == ExitStatus::Ok && !out.cleared) out.exit_status = ExitStatus::Pipeline;
  return finish();
}

}  // namespace beamgrasp::sim
