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

// Intersection over union of the solids two closed meshes bound (world mm), sampled at the centres
// of a spacing_mm lattice over both their bounds: for a model of one object against its truth
// when no beam lattice is shared (several objects on the table). 0 when either is empty.
double solid_iou(const TriangleMesh& a, const TriangleMesh& b, double spacing_mm = 1.0);

}  // namespace beamgrasp
