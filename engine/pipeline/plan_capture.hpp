// Steps 3-7 for one capture, as one call: the model (build_model, engine/model/model_pipeline.hpp),
// the grasps planned on it (III, engine/grasp/grasp.hpp), and what the sensors saw under each
// grasp's pads (engine/observe/surface_evidence.hpp). `beamgrasp plan` and the cycle
// (robot/cycle/run_cycle.hpp) both plan through plan_on_model, so a capture planned offline and
// the same capture planned in a run give the same grasps.
#pragma once

#include <array>
#include <vector>

#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/observe/surface_evidence.hpp"

namespace beamgrasp {

// How the pads' evidence is judged for a model carved with beams of `beam_size` mm.
EvidenceSettings evidence_settings_for(const ModelResult& model);

// Plans on the capture's model. With weigh_observed, the laser-observed facets rank pairs higher
// (PlanSettings::observed_weight): what the cycle does once it has looked again.
PlanResult plan_on_model(const Capture& capture, const ModelResult& model, const Gripper& gripper,
                         const PlanSettings& settings, bool weigh_observed = false);

// Both pads' evidence for each of `grasps`, best first (grasp.json's contact_evidence).
std::vector<std::array<EvidenceShares, 2>> pad_evidence(const Capture& capture, const ModelResult& model,
                                                        const PlanResult& plan, const std::vector<Grasp>& grasps,
                                                        const Gripper& gripper);

// What the model's surface rests on (area shares: laser-observed, only bounded by a silhouette,
// neither) and how much of its inside is unobserved (model.json's evidence).
struct ModelEvidence {
  EvidenceShares surface;
  UnobservedVolume volume;
};
// The unobserved volume is sampled at half a beam, but never finer than 1 mm: a share of the
// volume needs no finer lattice, and at 0.25 mm beams a 0.125 mm one took minutes where the model
// itself took under a second (BM_ModelEvidence keeps it in view).
inline constexpr double kFinestUnobservedSpacingMm = 1.0;
ModelEvidence model_evidence(const Capture& capture, const ModelResult& model);

// The paper's method (section II and III as published): single-interval beams and outer-contour
// fill, facets grouped globally, the jaw tip on the closing line.
void use_paper_method(ModelSettings& model, PlanSettings& plan);

struct CapturePlan {
  ModelResult model;
  PlanResult plan;
  std::vector<std::array<EvidenceShares, 2>> contact_evidence;  // of plan.grasps
  double plan_ms = 0;  // planning alone (the model's stages are in model.ms)
};

// The whole of `beamgrasp plan` on a model already built (stream_model_from_folder builds it while
// the capture is read): plan on it and judge the pads.
CapturePlan plan_capture(const Capture& capture, ModelResult model, const Gripper& gripper, const PlanSettings& settings);
// The same from the capture alone.
CapturePlan plan_capture(const Capture& capture, const ModelSettings& model_settings, const Gripper& gripper,
                         const PlanSettings& settings);

}  // namespace beamgrasp
