#include "robot/cycle/run_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/pipeline/plan_capture.hpp"

namespace beamgrasp::robot {

namespace {

// What the fixed plan left unobserved, looked at: choose the extra views, take them, and model
// and plan again with everything seen.
void look_again(Rig& rig, const CycleSettings& s, CycleLog& log, CycleResult& r,
                const std::function<cv::Mat()>& true_mask) {
  // The extra sweeps' frames at their own spacing (a slow rendered camera's override as the plan's).
  const double speed = s.acquire.sweep_speed_mm_s > 0 ? s.acquire.sweep_speed_mm_s
                                                      : s.extra.space.sweep_spacing_mm / rig.camera.frame_period_s();
  StageTimer choose(log, "choose extra views");
  r.extra_views = choose_extra_views(rig, rig.robot.state().joints, s.acquire.plan, r.acquisition.capture, *r.model,
                                     r.plan, s.gripper, speed, s.extra);
  choose.done();
  const ExtraViewChoice& x = *r.extra_views;
  const auto for_pads = std::count_if(x.plan.chosen.begin(), x.plan.chosen.end(), [](const ChosenView& c) { return c.for_pad >= 0; });
  log.event("extra views: " + std::to_string(x.chosen.size()) + " of " + std::to_string(x.reachable.size()) +
            " reachable candidates (" + std::to_string(for_pads) + " to light the best grasp's pads), " +
            std::to_string(x.plan.motion_s).substr(0, 4) + " s added to the arm's time (" + x.plan.stopped + ")");
  if (x.chosen.empty()) return;
  r.stage = CycleStage::Acquire;
  take_extra_views(rig, x.chosen, speed, log, r.acquisition, true_mask);

  r.stage = CycleStage::Model;
  StageTimer model_stage(log, "model (with extra views)");
  r.model = build_model(r.acquisition.capture, s.model);
  model_stage.done();
  const std::vector<Grasp> fixed_plan = r.plan.grasps;
  r.stage = CycleStage::Plan;
  StageTimer plan_stage(log, "plan (with extra views)");
  PlanSettings ps = s.plan;
  ps.observed_weight = s.extra.observed_weight;
  r.plan = plan_on_model(r.acquisition.capture, *r.model, s.gripper, ps, s.extra.observed_weight > 0);
  plan_stage.done();
  r.fallback_grasps = grasps_not_in(fixed_plan, r.plan.grasps);
}

}  // namespace

void choose_model_in(CycleSettings& cs, const ModelChoice& choice) {
  cs.model.beam_size = choice.beam_size;
  cs.model.carve.method = choice.carve;
  cs.model.silhouette_vertices = choice.silhouette_vertices;
  if (choice.paper) use_paper_method(cs.model, cs.plan);
  register_views_in(cs, choice.register_views);
  if (choice.silhouette_margin_px) {
    // With auto, the margin of the views left as the arm placed them; registered ones carve as found.
    if (choice.register_views == RegisterViews::Auto)
      cs.model.registration.refused_margin_px = *choice.silhouette_margin_px;
    else
      cs.model.silhouettes.margin_px = *choice.silhouette_margin_px;
  }
  if (choice.rim_tolerance_px)
    cs.model.rim_tolerance_px = cs.model.rim_tolerance_px_without_laser = *choice.rim_tolerance_px;
  // The model's stated error: a beam, plus what calibration and the arm add at the grasp.
  cs.pick.width_tolerance_mm = pick_width_tolerance(cs.pick, choice.beam_size);
}

void look_again_in(CycleSettings& cs, const LookAgain& look) {
  cs.extra_views = look.enabled;
  cs.extra.choice.max_extra = look.max_extra_views;
  cs.extra.choice.gain = look.gain;
  cs.extra.observed_weight = look.observed_weight;
}

std::vector<Grasp> grasps_not_in(const std::vector<Grasp>& grasps, const std::vector<Grasp>& already) {
  // The same grasp: tips within 1 mm, approach and closing axes within 3 degrees (the closing axis
  // either way: the pick tries both jaw orders), widths within 1 mm.
  const double cos_same = std::cos(3.0 * std::numbers::pi / 180.0);
  auto same = [&](const Grasp& a, const Grasp& b) {
    const Pose &A = a.world_from_tool, &B = b.world_from_tool;
    return (A.topRightCorner<3, 1>() - B.topRightCorner<3, 1>()).norm() <= 1.0 &&
           A.block<3, 1>(0, 2).dot(B.block<3, 1>(0, 2)) >= cos_same &&
           std::abs(A.block<3, 1>(0, 1).dot(B.block<3, 1>(0, 1))) >= cos_same && std::abs(a.width - b.width) <= 1.0;
  };
  std::vector<Grasp> out;
  for (const Grasp& g : grasps)
    if (std::none_of(already.begin(), already.end(), [&](const Grasp& k) { return same(g, k); })) out.push_back(g);
  return out;
}

void run_cycle(Rig& rig, const CycleSettings& settings, CycleLog& log, CycleResult& r,
               const std::function<cv::Mat()>& true_mask) {
  // The fingers keep the calibration's table error clear as well as the planner's own clearance.
  CycleSettings s = settings;
  s.plan.table_error_mm = std::max(s.plan.table_error_mm, rig.calibration.table_plane_rms_mm);
  r.stage = CycleStage::Acquire;
  acquire(rig, s.acquire, log, r.acquisition, true_mask);

  r.stage = CycleStage::Model;
  StageTimer model_stage(log, "model");
  r.model = build_model(r.acquisition.capture, s.model);
  model_stage.done();
  log.event("model: " + std::to_string(r.model->mesh.triangles.size()) + " triangles, " +
            std::to_string(r.model->surface_points.size()) + " surface points");

  r.stage = CycleStage::Plan;
  StageTimer plan_stage(log, "plan");
  r.plan = plan_on_model(r.acquisition.capture, *r.model, s.gripper, s.plan);
  plan_stage.done();
  // Where the extra views begin: the pick may go back through it.
  const Joints rest = rig.robot.state().joints;
  if (s.extra_views) {
    r.stage = CycleStage::Acquire;  // the extra views' motions first
    look_again(rig, s, log, r, true_mask);
  }
  if (r.plan.grasps.empty() && r.fallback_grasps.empty()) {
    log.event("plan: no grasp (" + r.plan.reason + ")");
    r.pick.reason = "no grasp was planned: " + r.plan.reason;
    return;
  }
  const Grasp& best = r.grasp_at(0);
  log.event("plan: " + std::to_string(r.plan.grasps.size()) + " ranked grasps (" +
            std::to_string(r.fallback_grasps.size()) + " more from the fixed plan), best width " +
            std::to_string(best.width).substr(0, 5) + " mm");

  r.stage = CycleStage::Pick;
  StageTimer pick_stage(log, "pick", &rig.robot);
  std::vector<Grasp> ranked = r.plan.grasps;
  ranked.insert(ranked.end(), r.fallback_grasps.begin(), r.fallback_grasps.end());
  r.pick = pick(rig, ranked, s.gripper, s.plan, s.pick, log, s.extra_views ? std::optional<Joints>(rest) : std::nullopt);
}

}  // namespace beamgrasp::robot
