#include "robot/sim/auto_views.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "engine/grasp.hpp"
#include "engine/surface_evidence.hpp"
#include "robot/cycle/extra_views.hpp"
#include "robot/sim/renderer.hpp"
#include "robot/sim/sim_run.hpp"
#include "robot/sim/workcell.hpp"

namespace beamgrasp::sim {

namespace {

// The model's footprint radius about the workspace's centre, plus the plan's laser margin: how far
// either side of the centre a turned sweep must run to cross everything the views kept.
double sweep_half_span(const TriangleMesh& model, const Eigen::Vector3d& centre, const robot::AcquisitionPlan& plan) {
  double r = 0;
  for (const Eigen::Vector3d& v : model.vertices) r = std::max(r, (v - centre).head<2>().norm());
  return std::min(r + plan.laser_margin, plan.workspace_size / 2);
}

}  // namespace

AutoViewReport add_next_best_views(SimCapture& sim, const TriangleMesh& object, const Pose& world_from_object,
                                   const SimRigSettings& s, const AutoViewSettings& a) {
  AutoViewReport report;
  Capture& c = sim.capture;
  // What the fixed plan saw: the model, its grasps, the evidence of its surface.
  const ModelResult model = build_model(c, a.model);
  const PlanResult grasps = plan_grasp(model.mesh, a.gripper, PlanSettings{});
  std::vector<Eigen::Vector3d> contacts;
  for (size_t i = 0; i < grasps.grasps.size() && int(i) < a.weighted_grasps; ++i)
    for (const Contact& k : grasps.grasps[i].contacts) contacts.push_back(k.point);
  EvidenceSettings es;
  es.beam_size = a.model.beam_size;
  const SurfaceEvidence evidence = surface_evidence(model.mesh, c, model.silhouettes, model.laser, es);

  // The candidates, and those the arm reaches from its rest pose.
  const Eigen::Vector3d centre = 0.5 * (c.workspace.min + c.workspace.max);
  const std::vector<ViewCandidate> all =
      robot::candidate_views(s.plan, centre, sweep_half_span(model.mesh, centre, s.plan), a.space);
  WorkcellSettings ws;
  ws.build_seed = 0;
  ws.lens_distortion = s.lens_distortion;
  SimWorkcell cell(default_arm(), object, world_from_object, ws);
  const robot::Rig rig = cell.rig(cell.as_built.as_calibration());
  const robot::Joints home = cell.robot.state().joints;
  const double speed = s.plan.laser_spacing / cell.camera.frame_period_s();
  report.reachable = robot::reachable_candidates(rig, home, all, speed);
  const std::vector<ViewCandidate>& reachable = report.reachable;
  report.candidates = all.size();

  NextViewSettings choice = a.choice;
  choice.evidence = es;
  auto ordered = [&](const std::vector<size_t>& picks) {
    std::vector<ViewCandidate> views;
    for (size_t k : picks) views.push_back(reachable[k]);
    return robot::in_motion_order(std::move(views), centre);
  };
  const MotionSeconds seconds = [&](const std::vector<size_t>& picks) {
    return robot::extra_views_motion_s(rig, home, ordered(picks), speed);
  };
  report.plan = choose_next_views(model.mesh, evidence, c, model.silhouettes, contacts, reachable, choice, seconds);
  std::vector<size_t> picks;
  for (const ChosenView& v : report.plan.chosen) picks.push_back(v.candidate);
  report.chosen = ordered(picks);
  if (report.chosen.empty()) return report;
  report.motion_s = report.plan.motion_s;

  // Render them as the fixed plan's views and frames are rendered.
  const SimScene scene(transformed(object, world_from_object));
  RenderSettings render = s.render;
  for (const ViewCandidate& v : report.chosen) {
    if (v.kind == ViewCandidate::Kind::Silhouette) {
      View view;
      view.camera_from_world = v.poses.front();
      render.seed = s.render.seed * 7919u + 2u + unsigned(c.views.size());
      view.image = scene.render_gray(c.camera, view.camera_from_world, render);
      sim.true_masks.push_back(scene.render_mask(c.camera, view.camera_from_world));
      c.views.push_back(std::move(view));
      ++report.views_added;
      continue;
    }
    if (!c.laser) continue;
    const LaserSettings ls{c.laser->plane_in_camera, c.laser->origin_in_camera.value_or(Eigen::Vector3d::Zero())};
    RenderSettings laser_render = s.render;
    laser_render.noise_sigma = s.laser_noise_sigma;
    for (const Pose& p : v.poses) {
      View f;
      f.camera_from_world = p;
      f.image = scene.render_laser(c.camera, p, ls, laser_render);
      c.laser->frames.push_back(std::move(f));
      ++report.frames_added;
    }
  }
  return report;
}

std::string auto_view_report_json(const AutoViewReport& r) {
  nlohmann::json j;
  j["candidates"] = r.candidates;
  j["reachable"] = r.reachable.size();
  j["unobserved_area_mm2"] = r.plan.unobserved_area;
  j["unobserved_weight"] = r.plan.unobserved_weight;
  j["stopped"] = r.plan.stopped;
  j["motion_s"] = r.motion_s;
  j["views_added"] = r.views_added;
  j["laser_frames_added"] = r.frames_added;
  j["passed_over_for_motion"] = r.plan.passed_over;
  nlohmann::json chosen = nlohmann::json::array();
  for (const ChosenView& c : r.plan.chosen) {
    const ViewCandidate& v = r.reachable[c.candidate];
    chosen.push_back({{"name", v.name},
                      {"kind", v.kind == ViewCandidate::Kind::Silhouette ? "view" : "laser_sweep"},
                      {"expected_gain", c.gain},
                      {"expected_area_mm2", c.area}});
  }
  j["chosen"] = chosen;  // in the order chosen (the capture has them in the order flown)
  nlohmann::json first = nlohmann::json::object();
  for (size_t k = 0; k < r.plan.first_gains.size() && k < r.reachable.size(); ++k)
    first[r.reachable[k].name] = r.plan.first_gains[k];
  j["first_gains"] = first;
  return j.dump(2) + "\n";
}

}  // namespace beamgrasp::sim
