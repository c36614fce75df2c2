// Accuracy of a model against a known object (synthetic captures only): the caller loads the truth;
// the pipeline never sees it.
#pragma once

#include "engine/carve/beam_volume.hpp"
#include "engine/core/mesh.hpp"

namespace beamgrasp {

struct ModelAccuracy {
  double iou = 0;              // at the beam size: nodes at beam centres
  double missed_fraction = 0;  // true nodes the model lacks / true nodes
  double top_rms = 0;          // mm, model top vs true top, over columns where both exist
  int true_nodes = 0, model_nodes = 0;
};

// truth_in_world: the true mesh placed in the world. model_mesh: the extracted model surface.
ModelAccuracy evaluate_model(const BeamModel& m, const BeamData& d, const TriangleMesh& model_mesh,
                             const TriangleMesh& truth_in_world);

}  // namespace beamgrasp
