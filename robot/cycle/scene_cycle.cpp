#include "robot/cycle/scene_cycle.hpp"

#include <cstdio>
#include <optional>

#include "base/error.hpp"
#include "engine/laser/stripe_reach.hpp"
#include "robot/cycle/extra_views.hpp"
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

void log_scene(const ScenePlan& scene, CycleLog& log) {
  int confirmed = 0;
  for (const SceneObject& o : scene.objects) confirmed += o.status == ObjectStatus::Confirmed;
  log.event("scene: " + std::to_string(scene.objects.size()) + " objects modelled (" + std::to_string(confirmed) +
            " confirmed by the laser), " + std::to_string(scene.ranked.size()) + " grasps clear of their neighbours");
  for (const ObjectPlan& op : scene.plans) log.event("  object " + std::to_string(op.object) + ": " + op.reason);
}

// The sweeps aimed at the objects the laser did not confirm, then the model and the plan again
// with their frames; the cube's top fitted again to what the laser now saw (full_top: before any
// lowering). Returns the joints the sweeps began at when any was taken (the pick may go back
// through them), else nullopt.
std::optional<Joints> aim_at_ambiguous(Rig& rig, const SceneCycleSettings& settings, const CycleSettings& s,
                                       double full_top, CycleLog& log, SceneAttempt& out,
                                       const std::function<cv::Mat()>& true_mask) {
  if (!settings.aimed.enabled) return std::nullopt;
  AimedSweepSettings every = settings.aimed;
  every.max_sweeps = int(out.scene.objects.size());
  out.ambiguous_before_aim = int(objects_to_aim_at(out.scene.objects, every).size());
  if (out.ambiguous_before_aim == 0) return std::nullopt;
  CycleResult& r = out.cycle;
  Capture& c = r.acquisition.capture;
  const double speed = s.acquire.sweep_speed_mm_s > 0 ? s.acquire.sweep_speed_mm_s
                                                      : s.acquire.plan.laser_spacing / rig.camera.frame_period_s();
  const Joints from = rig.robot.state().joints;
  SweepReach reach;
  if (c.laser) reach.visible_height_mm = sweep_visible_height(c.camera, *c.laser);
  reach.ceiling_mm = c.workspace.max.z();
  reach.full_top_mm = full_top;
  std::vector<std::string> why;
  const std::vector<ViewCandidate> chosen =
      choose_aimed_sweeps(rig, from, s.acquire.plan, out.scene.objects, reach,
                          c.laser ? c.laser->origin_in_camera : std::nullopt, speed, settings.aimed, &why);
  for (const std::string& w : why) log.event("aim: " + w);
  if (chosen.empty()) return std::nullopt;
  take_extra_views(rig, chosen, speed, log, r.acquisition, true_mask);
  for (const ViewCandidate& v : chosen) out.aimed_sweeps.push_back(v.name);
  StageTimer model_stage(log, "model (with aimed sweeps)");
  fit_scene_top(c, full_top, s.model.laser);
  r.model = build_model(c, s.model);
  model_stage.done();
  StageTimer plan_stage(log, "plan among neighbours (with aimed sweeps)");
  out.scene = plan_scene(*r.model, s.gripper, s.plan, settings.scene);
  plan_stage.done();
  log_scene(out.scene, log);
  return from;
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

  const double full_top = r.acquisition.capture.workspace.max.z();
  r.stage = CycleStage::Model;
  StageTimer model_stage(log, "model");
  prepare_scene_capture(r.acquisition.capture, s.model.laser);  // engine/scene/scene_objects.hpp
  r.model = build_model(r.acquisition.capture, s.model);
  model_stage.done();

  r.stage = CycleStage::Plan;
  StageTimer plan_stage(log, "plan among neighbours");
  out.scene = plan_scene(*r.model, s.gripper, s.plan, settings.scene);
  plan_stage.done();
  log_scene(out.scene, log);
  r.stage = CycleStage::Acquire;  // the aimed sweeps' motions
  const std::optional<Joints> rest = aim_at_ambiguous(rig, settings, s, full_top, log, out, true_mask);
  r.stage = CycleStage::Plan;
  r.plan.grasps = out.scene.ranked;
  r.plan.reason = out.scene.reason;
  if (out.scene.ranked.empty()) {
    r.pick.reason = "no grasp was planned: " + out.scene.reason;
    log.event("plan: " + r.pick.reason);
    return;
  }

  r.stage = CycleStage::Pick;
  StageTimer pick_stage(log, "pick", &rig.robot);
  r.pick = pick(rig, out.scene.ranked, s.gripper, s.plan, s.pick, log, rest);
  pick_stage.done();
  if (!r.pick.held) return;
  out.picked_object = out.scene.ranked_object[size_t(r.pick.rank)];
  log.event("picked object " + std::to_string(out.picked_object) + " of the scene");
  carry_to_drop_off(rig, settings, r.pick.world_from_tool, log);
  out.delivered = true;
}

}  // namespace beamgrasp::robot
