#include "io/grasp_io.hpp"

#include <fstream>

#include "base/error.hpp"
#include "engine/core/printable_text.hpp"
#include "engine/observe/grasp_observation.hpp"
#include "io/json_fields.hpp"

namespace beamgrasp::io {

namespace {

constexpr double kMinGripperMm = 0.1;
constexpr double kMaxGripperMm = 1000.0;

json contact_json(const Contact& c, double inward_excess, const EvidenceShares* evidence) {
  json j = {{"centroid", vector_json(c.centroid)}, {"normal", vector_json(c.patch_normal)}, {"area", c.area},
            {"point", vector_json(c.point)},      {"point_normal", vector_json(c.normal)},
            // How far the true surface may lie inside the model here (engine/observe/inward_excess.hpp).
            {"inward_excess", inward_excess}};
  // The surface under the pad: shares of its area observed by the laser, bounded by a silhouette,
  // or neither (engine/observe/surface_evidence.hpp).
  if (evidence)
    j["evidence"] = {{"laser", evidence->laser}, {"silhouette", evidence->silhouette}, {"none", evidence->none},
                     {"area", evidence->area}};
  return j;
}

json grasp_json(const Grasp& g, const std::array<EvidenceShares, 2>* evidence = nullptr) {
  return {{"world_from_tool", pose_json(g.world_from_tool)},
          {"width", g.width},
          {"contacts", {contact_json(g.contacts[0], g.inward_excess[0], evidence ? &(*evidence)[0] : nullptr),
                        contact_json(g.contacts[1], g.inward_excess[1], evidence ? &(*evidence)[1] : nullptr)}},
          {"common_projected_area", g.common_area},
          // force_closure: two soft-finger contacts (Nguyen) at `point`, with the patches' normals (`normal`;
          // PlanSettings::closure_on_patch_normals), engine/grasp/grasp.cpp;
          // robustness: fraction of seeded pose perturbations still in force closure.
          // gravity_lever_mm: the arm of the part's weight about the closing line (engine/grasp/grasp.hpp).
          {"quality",
           {{"force_closure", g.force_closure}, {"robustness", g.robustness}, {"gravity_lever_mm", g.gravity_lever_mm}}}};
}

}  // namespace

void write_grasp_file(const std::filesystem::path& file, const GraspFileInputs& in) {
  const PlanResult& p = *in.plan;
  const Gripper& gr = in.gripper;
  json j;
  j["format"] = "grasp/1";
  j["found"] = !p.grasps.empty();
  if (p.grasps.empty()) j["reason"] = p.reason;
  j["gripper"] = {{"max_opening", gr.max_opening}, {"jaw_width", gr.jaw_width}, {"jaw_length", gr.jaw_length},
                  {"finger_length", gr.finger_length}, {"finger_thickness", gr.finger_thickness}};
  if (!p.grasps.empty()) {
    const auto evidence_of = [&](size_t k) {
      return k < in.contact_evidence.size() ? &in.contact_evidence[k] : nullptr;
    };
    j["grasp"] = grasp_json(p.grasps.front(), evidence_of(0));
    if (!in.contact_evidence.empty()) {
      const GraspObservation o = judge_grasp_observation(in.contact_evidence, in.looked);
      json oj = {{"min_laser_share", o.min_laser_share},
                 {"pads_observed", o.pads_observed},
                 {"smaller_laser_share", o.smaller_laser_share},
                 {"first_observed_rank", o.first_observed_rank}};
      if (!o.pads_observed) oj["why_not"] = o.why_not;
      j["grasp"]["observation"] = oj;
    }
    json wps = json::array();
    for (const Waypoint& w : grasp_waypoints(p.grasps.front(), gr, in.settings)) {
      json wj = {{"name", w.name}, {"world_from_tool", pose_json(w.world_from_tool)}, {"opening", w.opening}};
      if (in.robot_from_world) wj["robot_from_tool"] = pose_json(*in.robot_from_world * w.world_from_tool);
      wps.push_back(wj);
    }
    j["waypoints"] = wps;
    json ranked = json::array();
    for (size_t k = 0; k < p.grasps.size(); ++k) ranked.push_back(grasp_json(p.grasps[k], evidence_of(k)));
    j["ranked"] = ranked;
  }
  json rejected = json::object();
  for (const auto& [reason, n] : p.rejected) rejected[rejection_text(reason)] = n;
  json each = json::array();
  for (const auto& x : p.rejections)
    each.push_back({{"patches", {x.patch_a, x.patch_b}}, {"common_projected_area", x.common_area}, {"reason", rejection_text(x.reason)}});
  j["candidates"] = {{"pairs", p.pairs}, {"accepted", p.grasps.size()}, {"rejected", rejected},
                     {"rejections", each}, {"patches", p.patches.size()}, {"pad_grasps", p.pad_grasps},
                     {"tight", p.tight_grasps}};
  if (in.robot_from_world) j["robot_from_world"] = pose_json(*in.robot_from_world);
  json t = json::object();
  for (const auto& [k, v] : in.timings_ms) t[k] = v;
  j["timings_ms"] = t;
  write_text_atomically(file.string(), j.dump(2) + "\n");
}

Gripper read_gripper(const std::filesystem::path& file) {
  return gripper_from_json(read_json_file(file.string(), "gripper file"), file);
}

Gripper gripper_from_json(const json& j, const std::filesystem::path& file) {
  if (!j.is_object()) throw InputError(file.string(), "expected a JSON object");
  Gripper g;
  auto field = [&](const char* key, double& value) {
    if (!j.contains(key)) return;
    value = number(j[key], file.string() + ": " + key);
    if (!(value > 0)) throw InputError(file.string() + ": " + key, "must be positive");
    // No parallel-jaw gripper is a metre across; past that the planner's casts leave Embree's range.
    if (value < kMinGripperMm)
      throw InputError(file.string() + ": " + key, number_text(value) + " mm is under the least of " +
                                                      number_text(kMinGripperMm) + " mm");
    if (value > kMaxGripperMm)
      throw InputError(file.string() + ": " + key, number_text(value) + " mm is over the limit of " +
                                                      std::to_string(int(kMaxGripperMm)) + " mm");
  };
  field("max_opening", g.max_opening);
  field("jaw_width", g.jaw_width);
  field("jaw_length", g.jaw_length);
  field("finger_length", g.finger_length);
  field("finger_thickness", g.finger_thickness);
  if (g.jaw_length > g.finger_length) throw InputError(file.string() + ": jaw_length", "longer than the finger");
  return g;
}

}  // namespace beamgrasp::io
