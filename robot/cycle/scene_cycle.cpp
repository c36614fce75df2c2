#include "robot/cycle/scene_cycle.hpp"

#include <cstdio>

#include "base/error.hpp"
#include "robot/motion.hpp"

namespace beamgrasp::robot {

SceneCycleSettings scene_cycle_settings(const CycleSettings& cycle, double disc_mm, const Eigen::Vector2d& disc_centre) {
  SceneCycleSettings s;
  s.cycle = cycle;
  s.disc_mm = disc_mm;
  s.disc_centre = disc_centre;
  s.drop_off = Eigen::Vector3d(disc_centre.x(), disc_centre.y() + disc_mm / 2 + 50.0, 150.0);
  s.cycle.acquire.plan = widened_for_scene(cycle.acquire.plan, disc_mm, disc_centre);
  // The top view no longer re-centres when its silhouette meets the border: with several objects
  // that is a neighbour at the edge, not the object off centre.
  s.cycle.acquire.max_recentre = 0;
  s.cycle.acquire.nearer_views = true;
  s.scene.neighbour_clearance_mm = std::max(s.scene.neighbour_clearance_mm, cycle.pick.width_tolerance_mm);
  return s;
}

namespace {

// The held object to the drop-off: up to its height over the point beside the disc, let go.
void carry_to_drop_off(Rig& rig, const SceneCycleSettings& s, const Pose& held_at, CycleLog& log) {
  Pose drop = held_at;
  drop.topRightCorner<3, 1>() = s.drop_off;
  rig.robot.move(rig.flange_for_tool(drop), MotionKind::Joint, "drop-off");
  rig.robot.open_gripper(s.cycle.gripper.max_opening);
  log.event("carried to the drop-off and let go");
}

}  // namespace

void run_scene_attempt(Rig& rig, const SceneCycleSettings& settings, CycleLog& log, SceneAttempt& out,
                       const std::function<cv::Mat()>& true_mask) {
  CycleSettings s = settings.cycle;
  s.plan.table_error_mm = std::max(s.plan.table_error_mm, rig.calibration.table_plane_rms_mm);
  CycleResult& r = out.cycle;
  r.stage = CycleStage::Acquire;
  try {
    acquire(rig, s.acquire, log, r.acquisition, true_mask);
  } catch (const PipelineError&) {
    // The overview alone was taken and it shows nothing: the table is clear. Anything later is a
    // real failure of the acquisition.
    if (!r.acquisition.capture.views.empty() || r.acquisition.capture.overview) throw;
    out.table_empty = true;
    log.event("overview: no object on the table");
    return;
  }

  prepare_scene_capture(r.acquisition.capture, s.model.laser);  // engine/scene/scene_objects.hpp
  r.stage = CycleStage::Model;
  StageTimer model_stage(log, "model");
  r.model = build_model(r.acquisition.capture, s.model);
  model_stage.done();

  r.stage = CycleStage::Plan;
  StageTimer plan_stage(log, "plan among neighbours");
  out.scene = plan_scene(*r.model, s.gripper, s.plan, settings.scene);
  plan_stage.done();
  int confirmed = 0;
  for (const SceneObject& o : out.scene.objects) confirmed += o.status == ObjectStatus::Confirmed;
  log.event("scene: " + std::to_string(out.scene.objects.size()) + " objects modelled (" + std::to_string(confirmed) +
            " confirmed by the laser), " + std::to_string(out.scene.ranked.size()) + " grasps clear of their neighbours");
  for (const ObjectPlan& op : out.scene.plans)
    log.event("  object " + std::to_string(op.object) + ": " + op.reason);
  r.plan.grasps = out.scene.ranked;
  r.plan.reason = out.scene.reason;
  if (out.scene.ranked.empty()) {
    r.pick.reason = "no grasp was planned: " + out.scene.reason;
    log.event("plan: " + r.pick.reason);
    return;
  }

  r.stage = CycleStage::Pick;
  StageTimer pick_stage(log, "pick", &rig.robot);
  r.pick = pick(rig, out.scene.ranked, s.gripper, s.plan, s.pick, log);
  pick_stage.done();
  if (!r.pick.held) return;
  out.picked_object = out.scene.ranked_object[size_t(r.pick.rank)];
  log.event("picked object " + std::to_string(out.picked_object) + " of the scene");
  carry_to_drop_off(rig, settings, r.pick.world_from_tool, log);
  out.delivered = true;
}

}  // namespace beamgrasp::robot
