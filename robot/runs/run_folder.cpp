#include "robot/runs/run_folder.hpp"

#include "io/capture_io.hpp"
#include "io/grasp_io.hpp"
#include "io/mesh_io.hpp"
#include "engine/pipeline/plan_capture.hpp"
#include "robot/sim/capture_renderer.hpp"

namespace beamgrasp::robot {

namespace {

// How the run looked, for grasp.json's observation (engine/observe/grasp_observation.hpp).
std::string looked_clause(const std::optional<ExtraViewChoice>& extra) {
  if (!extra) return "the run took no extra views (--views fixed; --views auto looks again)";
  if (extra->chosen.empty())
    return "the next-best views found nothing worth taking among " + std::to_string(extra->reachable.size()) +
           " reachable candidates (" + extra->plan.stopped + ")";
  return "after " + std::to_string(extra->chosen.size()) + " extra views and sweeps (the choice stopped: " +
         extra->plan.stopped + ")";
}

}  // namespace

io::RunReport run_report(const RunRequest& request, const RunOutcome& o, const CycleLog& log) {
  io::RunReport r;
  r.robot = request.robot;
  r.object = request.object;
  r.pose = request.pose;
  r.seed = request.seed;
  r.errors = {request.errors.pose_mm,      request.errors.pose_deg,        request.errors.hand_eye_mm,
              request.errors.hand_eye_deg, request.errors.laser_timing_ms, request.errors.seed};
  r.calibration = {request.calibration_file.empty() ? "calibrated" : request.calibration_file,
                   o.calibration.reprojection_px, o.calibration.laser_plane_rms_mm, o.calibration.images};
  for (const StageReport& st : log.stages) r.stages.push_back({st.name, st.wall_ms, st.motion_s});
  r.motion_s = o.motion_s;
  r.events = log.events;
  r.error = o.error;
  r.stop_confirmed = o.stop_confirmed;
  r.failure_stage = run_stage_name(o.failure_stage);
  r.failure_reason = o.failure_reason;
  const PickResult& pick = o.result.pick;
  r.pick.held = pick.held;
  r.pick.rank = pick.rank;
  r.pick.reason = pick.reason;
  for (const PickAttempt& a : pick.attempts)
    r.pick.attempts.push_back({a.rank, a.flipped, a.outcome, a.planned_width, a.measured_width, a.width_low, a.width_high});
  r.pick.truth_pad_rays = o.truth_geometric;
  r.pick.truth_physics = o.truth_physics;
  r.pick.physics_detail = o.physics_detail;
  if (o.accuracy && o.result.model)
    r.model = io::RunReport::Model{o.result.model->mesh.triangles.size(), o.accuracy->iou, o.accuracy->missed_fraction,
                                   o.accuracy->top_rms};
  if (o.result.model && o.result.model->registration) {
    const ViewRegistration& g = *o.result.model->registration;
    io::RunReport::Registration rr;
    rr.accepted = g.accepted;
    rr.common_x_mm = g.common_mm.x();
    rr.common_y_mm = g.common_mm.y();
    for (const Eigen::Vector2d& v : g.view_mm) rr.largest_own_mm = std::max(rr.largest_own_mm, v.norm());
    rr.incoherence_before_px = g.incoherence_before_px;
    rr.incoherence_after_px = g.incoherence_after_px;
    rr.volume_before_mm3 = g.volume_before_mm3;
    rr.volume_after_mm3 = g.volume_after_mm3;
    rr.ms = g.ms;
    r.registration = rr;
  }
  return r;
}

void write_run_folder(const std::filesystem::path& folder, const io::RunReport& report, RunOutcome& o,
                      const TriangleMesh& object_mesh, const Gripper& gripper) {
  if (o.calibrated) write_calibration(folder / "calibration.json", o.calibration);
  Capture& c = o.result.acquisition.capture;
  if (!c.views.empty()) {
    if (o.simulated_camera) {
      c.truth = Truth{"truth/object.ply", o.world_from_object};
      sim::SimCapture sc{c, object_mesh, o.result.acquisition.true_masks};
      sim::write_sim_capture(sc, folder / "capture");
    } else {
      io::write_capture(c, folder / "capture");
    }
  }
  if (o.result.model) {
    io::GraspFileInputs gi;
    gi.plan = &o.result.plan;
    gi.gripper = gripper;
    const CycleSettings cycle;  // the settings the run planned with
    gi.settings = cycle.plan;
    gi.robot_from_world = o.calibration.robot_from_world;
    const ModelTimings& ms = o.result.model->ms;
    gi.timings_ms = {{"silhouettes", ms.silhouettes}, {"carve", ms.carve}, {"laser", ms.laser}, {"combine", ms.combine + ms.mesh}};
    gi.contact_evidence = pad_evidence(c, *o.result.model, o.result.plan, o.result.plan.grasps, gripper);
    gi.looked = looked_clause(o.result.extra_views);
    io::write_grasp_file(folder / "grasp.json", gi);
    io::write_ply(folder / "model.ply", o.result.model->mesh);
  }
  io::write_run_report(folder / "run.json", report);
}

}  // namespace beamgrasp::robot
