#include "robot/sim/auto_views.hpp"

#include <nlohmann/json.hpp>

#include "engine/grasp/grasp.hpp"
#include "robot/cycle/extra_views.hpp"
#include "robot/sim/renderer.hpp"
#include "robot/sim/workcell.hpp"

namespace beamgrasp::sim {

AutoViewReport add_next_best_views(SimCapture& sim, const TriangleMesh& object, const Pose& world_from_object,
                                   const SimRigSettings& s, const AutoViewSettings& a) {
  AutoViewReport report;
  Capture& c = sim.capture;
  // What the fixed plan saw: the model and its grasps; the arm (as drawn) at its rest pose.
  const ModelResult model = build_model(c, a.model);
  const PlanResult grasps = plan_grasp(model.mesh, a.gripper, PlanSettings{});
  WorkcellSettings ws;
  ws.build_seed = 0;
  ws.lens_distortion = s.lens_distortion;
  SimWorkcell cell(default_arm(), object, world_from_object, ws);
  const robot::Rig rig = cell.rig(cell.as_built.as_calibration());
  const double speed = a.extra.space.sweep_spacing_mm / cell.camera.frame_period_s();
  report.choice = robot::choose_extra_views(rig, cell.robot.state().joints, s.plan, c, model, grasps, a.gripper, speed, a.extra);
  if (report.choice.chosen.empty()) return report;

  // Render them as the fixed plan's views and frames are rendered.
  const SimScene scene(transformed(object, world_from_object));
  RenderSettings render = s.render;
  for (const ViewCandidate& v : report.choice.chosen) {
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

std::string extra_view_json(const robot::ExtraViewChoice& r) {
  nlohmann::json j;
  j["candidates"] = r.candidates;
  j["reachable"] = r.reachable.size();
  // The rim gain counts surface, the volumetric gain volume (engine/observe/next_views.hpp).
  const bool by_volume = r.plan.gain == NextViewGain::Volume;
  const char* settled_key = by_volume ? "expected_volume_mm3" : "expected_area_mm2";
  j["gain"] = by_volume ? "volume" : "rim";
  j[by_volume ? "unobserved_volume_mm3" : "unobserved_area_mm2"] = r.plan.unobserved_area;
  j["unobserved_weight"] = r.plan.unobserved_weight;
  j["stopped"] = r.plan.stopped;
  j["motion_s"] = r.plan.motion_s;
  j["passed_over_for_motion"] = r.plan.passed_over;
  nlohmann::json chosen = nlohmann::json::array();
  for (const ChosenView& c : r.plan.chosen) {
    const ViewCandidate& v = r.reachable[c.candidate];
    chosen.push_back({{"name", v.name},
                      {"kind", v.kind == ViewCandidate::Kind::Silhouette ? "view" : "laser_sweep"},
                      {"expected_gain", c.gain},
                      {"for_pad", c.for_pad},
                      {settled_key, c.area}});
  }
  j["chosen"] = chosen;  // in the order chosen
  nlohmann::json flown = nlohmann::json::array();
  for (const ViewCandidate& v : r.chosen) flown.push_back(v.name);
  j["flown"] = flown;    // the order the arm takes them, as the capture holds them
  nlohmann::json first = nlohmann::json::object();
  for (size_t k = 0; k < r.plan.first_gains.size() && k < r.reachable.size(); ++k)
    first[r.reachable[k].name] = r.plan.first_gains[k];
  j["first_gains"] = first;
  return j.dump(2) + "\n";
}

}  // namespace beamgrasp::sim
