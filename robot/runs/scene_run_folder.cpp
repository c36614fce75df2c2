#include "robot/runs/scene_run_folder.hpp"

#include <cstdio>

#include "io/json_fields.hpp"
#include "io/mesh_io.hpp"
#include "io/output_folder.hpp"
#include "robot/sim/capture_renderer.hpp"

namespace beamgrasp::robot {

namespace {

using nlohmann::json;

std::string numbered(size_t k) {
  char b[16];
  std::snprintf(b, sizeof b, "%02zu", k);
  return b;
}

json grasp_json(const Grasp& g) {
  const Eigen::Vector3d tip = g.world_from_tool.topRightCorner<3, 1>();
  const Eigen::Vector3d y = g.world_from_tool.block<3, 1>(0, 1), z = g.world_from_tool.block<3, 1>(0, 2);
  return {{"tip_mm", {tip.x(), tip.y(), tip.z()}},
          {"closing_axis", {y.x(), y.y(), y.z()}},
          {"approach_axis", {z.x(), z.y(), z.z()}},
          {"width_mm", g.width},
          {"common_area_mm2", g.common_area},
          {"robustness", g.robustness},
          {"gravity_lever_mm", g.gravity_lever_mm}};
}

}  // namespace

json scene_run_json(const SceneRunRequest& q, const sim::SceneRunOutcome& o, const CycleLog& log) {
  auto name_of = [&](int k) { return k >= 0 && size_t(k) < o.layout.size() ? o.layout[size_t(k)].object.name : std::string(); };
  auto names = [&](const std::vector<int>& ks) {
    json a = json::array();
    for (int k : ks) a.push_back(name_of(k));
    return a;
  };
  json j;
  j["format"] = "scene-run/1";
  j["robot"] = q.robot;
  j["objects_requested"] = q.objects;
  j["seed"] = q.seed;
  j["errors"] = {{"pose_mm", q.errors.pose_mm},         {"pose_deg", q.errors.pose_deg},
                 {"hand_eye_mm", q.errors.hand_eye_mm}, {"hand_eye_deg", q.errors.hand_eye_deg},
                 {"laser_timing_ms", q.errors.laser_timing_ms}};
  j["calibration"] = {{"source", q.calibration_file.empty() ? "calibrated" : q.calibration_file},
                      {"reprojection_px", o.calibration.reprojection_px},
                      {"laser_plane_rms_mm", o.calibration.laser_plane_rms_mm}};
  j["layout"] = json::array();
  for (const sim::PlacedObject& p : o.layout)
    j["layout"].push_back({{"name", p.object.name}, {"world_from_object", io::pose_json(p.world_from_object)}});
  j["cleared"] = o.cleared;
  j["objects"] = o.layout.size();
  j["picked"] = o.picked;
  j["left"] = names(o.left);
  j["knocked_off"] = names(o.knocked_off);
  j["reason"] = o.reason;
  if (!o.error.empty()) j["error"] = o.error;
  j["attempts"] = json::array();
  for (size_t a = 0; a < o.attempts.size(); ++a) {
    const sim::SceneAttemptRecord& r = o.attempts[a];
    json ja;
    ja["number"] = a + 1;
    ja["on_table"] = names(r.on_table);
    ja["verdict"] = r.verdict;
    ja["held"] = r.held;
    ja["reason"] = r.reason;
    ja["true_object"] = r.true_object >= 0 ? json(name_of(r.true_object)) : json(nullptr);
    ja["knocked_off"] = names(r.knocked_off);
    ja["motion_s"] = r.motion_s;
    ja["host_ms"] = r.host_ms;
    if (r.planned_width) ja["planned_width_mm"] = *r.planned_width;
    if (r.true_width) ja["true_width_mm"] = *r.true_width;
    const ScenePlan& sp = r.cycle.scene;
    ja["ambiguous_before_aim"] = r.cycle.ambiguous_before_aim;
    ja["aimed_sweeps"] = r.cycle.aimed_sweeps;
    ja["modelled"] = json::array();
    for (size_t k = 0; k < sp.objects.size(); ++k) {
      const SceneObject& so = sp.objects[k];
      json jo = {{"status", object_status_name(so.status)},
                 {"evidence", so.evidence},
                 {"split_from_neighbour", so.split_from_neighbour},
                 {"volume_mm3", so.volume_mm3},
                 {"laser_points", so.laser_points},
                 {"views_needing", so.views_needing},
                 {"bounds_mm", {{so.lo.x(), so.lo.y(), so.lo.z()}, {so.hi.x(), so.hi.y(), so.hi.z()}}}};
      for (size_t rank = 0; rank < sp.plans.size(); ++rank)
        if (sp.plans[rank].object == int(k)) {
          jo["pick_order"] = rank;
          jo["plan"] = sp.plans[rank].reason;
          jo["clear_grasps"] = sp.plans[rank].plan.grasps.size();
        }
      ja["modelled"].push_back(jo);
    }
    ja["picked_modelled_object"] = r.cycle.picked_object >= 0 ? json(r.cycle.picked_object) : json(nullptr);
    const PickResult& pick = r.cycle.cycle.pick;
    if (pick.rank >= 0 && size_t(pick.rank) < sp.ranked.size()) ja["grasp"] = grasp_json(sp.ranked[size_t(pick.rank)]);
    ja["pick_attempts"] = json::array();
    for (const PickAttempt& pa : pick.attempts)
      ja["pick_attempts"].push_back({{"rank", pa.rank},
                                     {"object", pa.rank >= 0 && size_t(pa.rank) < sp.ranked_object.size()
                                                    ? json(sp.ranked_object[size_t(pa.rank)]) : json(nullptr)},
                                     {"outcome", pa.outcome},
                                     {"planned_width_mm", pa.planned_width},
                                     {"measured_width_mm", pa.measured_width}});
    j["attempts"].push_back(ja);
  }
  j["stages"] = json::array();
  for (const StageReport& st : log.stages) j["stages"].push_back({{"name", st.name}, {"wall_ms", st.wall_ms}, {"motion_s", st.motion_s}});
  j["events"] = log.events;
  j["motion_s"] = o.motion_s;
  j["host_ms"] = o.host_ms;
  return j;
}

void write_scene_run_folder(const std::filesystem::path& folder, const SceneRunRequest& q, const sim::SceneRunOutcome& o,
                            const CycleLog& log) {
  if (o.calibrated) write_calibration(folder / "calibration.json", o.calibration);
  for (size_t a = 0; a < o.attempts.size(); ++a) {
    const sim::SceneAttemptRecord& r = o.attempts[a];
    const std::filesystem::path dir = folder / "attempts" / numbered(a + 1);
    const Capture& c = r.cycle.cycle.acquisition.capture;
    if (!c.views.empty()) {
      sim::SimCapture sc{c, {}, r.cycle.cycle.acquisition.true_masks, {}};
      Truth truth{"truth/object.ply", Pose::Identity(), {}};
      for (size_t k = 0; k < r.on_table.size(); ++k) {
        const sim::SimObject& obj = o.layout[size_t(r.on_table[k])].object;
        append_mesh(sc.object_mesh, transformed(obj.mesh, r.poses[k]));
        truth.objects.push_back({obj.name, "truth/objects/" + numbered(k) + ".ply", r.poses[k]});
        sc.object_meshes.push_back(obj.mesh);
      }
      sc.capture.truth = truth;
      sim::write_sim_capture(sc, dir / "capture");
    }
    if (r.cycle.cycle.model) io::write_ply(dir / "model.ply", r.cycle.cycle.model->mesh);
    for (size_t k = 0; k < r.cycle.scene.objects.size(); ++k)
      io::write_ply(dir / "objects" / (numbered(k) + ".ply"), r.cycle.scene.objects[k].mesh);
  }
  io::write_file_atomically(folder / "run.json", scene_run_json(q, o, log).dump(2) + "\n");
}

}  // namespace beamgrasp::robot
