#include "engine/pipeline/plan_capture.hpp"

#include <algorithm>

#include "base/stopwatch.hpp"
#include "engine/observe/inward_excess.hpp"

namespace beamgrasp {

EvidenceSettings evidence_settings_for(const ModelResult& model) {
  EvidenceSettings es;
  es.beam_size = model.beams.beam_size;
  return es;
}

PlanResult plan_on_model(const Capture& capture, const ModelResult& model, const Gripper& gripper,
                         const PlanSettings& settings, bool weigh_observed) {
  PlanResult plan;
  if (!weigh_observed) {
    plan = plan_grasp(model.mesh, gripper, settings);
  } else {
    const SurfaceEvidence seen =
        surface_evidence(model.mesh, capture, model.silhouettes, model.laser, evidence_settings_for(model));
    plan = plan_grasp(model.mesh, gripper, settings, laser_observed(seen));
  }
  state_inward_excess(plan.grasps, plan, model.laser, evidence_settings_for(model), gripper);
  return plan;
}

std::vector<std::array<EvidenceShares, 2>> pad_evidence(const Capture& capture, const ModelResult& model,
                                                        const PlanResult& plan, const std::vector<Grasp>& grasps,
                                                        const Gripper& gripper) {
  // Judged on the plan's surface, where the pads rest, not on the model's mesh.
  const SurfaceEvidence seen =
      surface_evidence(plan.surface, capture, model.silhouettes, model.laser, evidence_settings_for(model));
  return grasp_evidence(plan.surface, seen, grasps, gripper);
}

ModelEvidence model_evidence(const Capture& capture, const ModelResult& model) {
  const SurfaceEvidence ev =
      surface_evidence(model.mesh, capture, model.silhouettes, model.laser, evidence_settings_for(model));
  const double spacing = std::max(model.beams.beam_size / 2, kFinestUnobservedSpacingMm);
  return ModelEvidence{ev.whole, unobserved_volume(model.mesh, ev, spacing)};
}

void use_paper_method(ModelSettings& model, PlanSettings& plan) {
  model.paper = true;
  plan.patches.connected = false;
  plan.pad_seat = 0;  // the paper put the jaw tip on the closing line
  plan.gravity_lever_scale_mm = 0;  // and ranked the pairs by their common area alone
}

CapturePlan plan_capture(const Capture& capture, ModelResult model, const Gripper& gripper, const PlanSettings& settings) {
  const Stopwatch planning;
  PlanResult plan = plan_on_model(capture, model, gripper, settings);
  const double plan_ms = planning.ms();
  std::vector<std::array<EvidenceShares, 2>> evidence = pad_evidence(capture, model, plan, plan.grasps, gripper);
  return CapturePlan{std::move(model), std::move(plan), std::move(evidence), plan_ms};
}

CapturePlan plan_capture(const Capture& capture, const ModelSettings& model_settings, const Gripper& gripper,
                         const PlanSettings& settings) {
  return plan_capture(capture, build_model(capture, model_settings), gripper, settings);
}

}  // namespace beamgrasp
