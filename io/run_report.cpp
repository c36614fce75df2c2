#include "io/run_report.hpp"

#include "io/json_fields.hpp"

namespace beamgrasp::io {

std::string run_status(const RunReport& r) {
  if (r.stop_confirmed && !*r.stop_confirmed) return "stop not confirmed";
  if (!r.error.empty()) return "stopped";
  return r.pick.held ? "held" : "not held";
}

nlohmann::json run_report_json(const RunReport& r) {
  json run;
  run["format"] = "run/1";
  run["robot"] = r.robot;
  run["object"] = r.object;
  run["pose"] = r.pose;
  run["seed"] = r.seed;
  const RunReport::Errors& e = r.errors;
  run["errors"] = {{"robot_pose_mm", e.pose_mm},   {"robot_pose_deg", e.pose_deg},
                   {"hand_eye_mm", e.hand_eye_mm}, {"hand_eye_deg", e.hand_eye_deg},
                   {"laser_timing_ms", e.laser_timing_ms}, {"seed", e.seed}};
  run["calibration"] = {{"source", r.calibration.source},
                        {"reprojection_px", r.calibration.reprojection_px},
                        {"laser_plane_rms_mm", r.calibration.laser_plane_rms_mm},
                        {"images", r.calibration.images}};
  json stages = json::array();
  double compute_ms = 0;
  for (const auto& st : r.stages) {
    stages.push_back({{"name", st.name}, {"wall_ms", st.wall_ms}, {"motion_s", st.motion_s}});
    compute_ms += st.wall_ms;
  }
  run["stages"] = stages;
  run["motion_s"] = r.motion_s;
  run["wall_ms"] = compute_ms;
  run["events"] = r.events;
  run["status"] = run_status(r);
  if (!r.error.empty()) run["error"] = r.error;
  if (r.stop_confirmed) run["stop"] = *r.stop_confirmed ? "confirmed" : "NOT confirmed: power the arm down";
  if (!r.failure_stage.empty()) run["failure"] = {{"stage", r.failure_stage}, {"reason", r.failure_reason}};
  json pick = {{"held", r.pick.held}, {"rank", r.pick.rank}, {"reason", r.pick.reason}};
  json attempts = json::array();
  for (const auto& a : r.pick.attempts)
    attempts.push_back({{"rank", a.rank}, {"jaws_flipped", a.jaws_flipped}, {"outcome", a.outcome},
                        {"planned_width", a.planned_width}, {"measured_width", a.measured_width},
                        {"accepted_width", {a.width_low, a.width_high}}});
  pick["attempts"] = attempts;
  if (r.pick.truth_pad_rays || r.pick.truth_physics) {
    json truth;
    if (r.pick.truth_pad_rays) truth["pad_rays"] = *r.pick.truth_pad_rays;
    if (r.pick.truth_physics) {
      truth["physics"] = *r.pick.truth_physics;
      truth["physics_detail"] = r.pick.physics_detail;
    }
    pick["truth"] = truth;
    pick["held_on_truth"] = r.pick.truth_physics ? *r.pick.truth_physics : *r.pick.truth_pad_rays;
  }
  run["pick"] = pick;
  if (r.model)
    run["model"] = {{"triangles", r.model->triangles}, {"combined_iou", r.model->combined_iou},
                    {"missed_fraction", r.model->missed_fraction}, {"top_rms_mm", r.model->top_rms_mm}};
  if (r.registration) {
    const RunReport::Registration& g = *r.registration;
    run["registration"] = {{"accepted", g.accepted},
                           {"common_mm", {g.common_x_mm, g.common_y_mm}},
                           {"largest_own_mm", g.largest_own_mm},
                           {"incoherence_px", {{"before", g.incoherence_before_px}, {"after", g.incoherence_after_px}}},
                           {"volume_mm3", {{"before", g.volume_before_mm3}, {"after", g.volume_after_mm3}}},
                           {"ms", g.ms}};
  }
  return run;
}

void write_run_report(const std::filesystem::path& file, const RunReport& r) {
  write_text_atomically(file.string(), run_report_json(r).dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

}  // namespace beamgrasp::io
