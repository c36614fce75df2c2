#include "robot/cycle/run_cycle.hpp"

#include <chrono>

namespace beamgrasp::robot {

void run_cycle(Rig& rig, const CycleSettings& s, CycleLog& log, CycleResult& r,
               const std::function<cv::Mat()>& true_mask) {
  acquire(rig, s.acquire, log, r.acquisition, true_mask);

  const auto t0 = std::chrono::steady_clock::now();
  r.model = build_model(r.acquisition.capture, s.model);
  const auto t1 = std::chrono::steady_clock::now();
  log.stages.push_back({"model", std::chrono::duration<double, std::milli>(t1 - t0).count(), 0.0});
  log.event("model: " + std::to_string(r.model->mesh.triangles.size()) + " triangles, " +
            std::to_string(r.model->surface_points.size()) + " surface points");

  r.plan = plan_grasp(r.model->mesh, s.gripper, s.plan);
  log.stages.push_back(
      {"plan", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count(), 0.0});
  if (r.plan.grasps.empty()) {
    log.event("plan: no grasp (" + r.plan.reason + ")");
    r.pick.reason = "no grasp was planned: " + r.plan.reason;
    return;
  }
  log.event("plan: " + std::to_string(r.plan.grasps.size()) + " ranked grasps, best width " +
            std::to_string(r.plan.grasps.front().width).substr(0, 5) + " mm");

  const auto t2 = std::chrono::steady_clock::now();
  const double m0 = rig.robot.motion_seconds();
  r.pick = pick(rig, r.plan.grasps, s.gripper, s.plan, s.pick, log);
  log.stages.push_back({"pick", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t2).count(),
                        rig.robot.motion_seconds() - m0});
}

}  // namespace beamgrasp::robot
