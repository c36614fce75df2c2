#include "robot/cycle/run_cycle.hpp"

namespace beamgrasp::robot {

void run_cycle(Rig& rig, const CycleSettings& s, CycleLog& log, CycleResult& r,
               const std::function<cv::Mat()>& true_mask) {
  acquire(rig, s.acquire, log, r.acquisition, true_mask);

  StageTimer model_stage(log, "model");
  r.model = build_model(r.acquisition.capture, s.model);
  model_stage.done();
  log.event("model: " + std::to_string(r.model->mesh.triangles.size()) + " triangles, " +
            std::to_string(r.model->surface_points.size()) + " surface points");

  StageTimer plan_stage(log, "plan");
  r.plan = plan_grasp(r.model->mesh, s.gripper, s.plan);
  plan_stage.done();
  if (r.plan.grasps.empty()) {
    log.event("plan: no grasp (" + r.plan.reason + ")");
    r.pick.reason = "no grasp was planned: " + r.plan.reason;
    return;
  }
  log.event("plan: " + std::to_string(r.plan.grasps.size()) + " ranked grasps, best width " +
            std::to_string(r.plan.grasps.front().width).substr(0, 5) + " mm");

  StageTimer pick_stage(log, "pick", &rig.robot);
  r.pick = pick(rig, r.plan.grasps, s.gripper, s.plan, s.pick, log);
}

}  // namespace beamgrasp::robot
