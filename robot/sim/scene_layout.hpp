// Several objects on the simulated table: where each rests, drawn from a seed. Each takes one of
// its stable resting orientations and a yaw; the footprints (the objects' outlines seen from
// above) lie within a disc and never overlap; in a share of the scenes one object is slid against
// another until they touch. Then the whole scene is dropped in the physics simulation and settled,
// so that what is rendered and what is later picked rest as the physics has them.
#pragma once

#include <vector>

#include "engine/core/pose.hpp"
#include "robot/sim/solids.hpp"

namespace beamgrasp::sim {

struct PlacedObject {
  SimObject object;
  Pose world_from_object = Pose::Identity();
};

struct SceneLayoutSettings {
  double disc_mm = 160.0;        // the footprints lie within a disc this wide about `centre`
  Eigen::Vector2d centre{25.0, 0.0};  // world mm (robot/cycle/scene_cycle.hpp says why not the origin)
  double min_gap_mm = 12.0;      // apart, where they do not touch: room for a finger between
  double touching_share = 0.4;   // of the scenes: one object slid against another
  bool settle = true;            // dropped and settled in the physics simulation
};

// Throws InputError when the objects cannot be laid out in the disc (too many, or too large).
std::vector<PlacedObject> lay_out_scene(const std::vector<SimObject>& objects, unsigned seed,
                                        const SceneLayoutSettings& settings = {});

// The smallest gap between the footprints of two placed objects, mm (0 when they touch or overlap).
double footprint_gap(const PlacedObject& a, const PlacedObject& b);

// The scene's objects as one mesh, world coordinates: what the renderer draws.
TriangleMesh scene_mesh(const std::vector<PlacedObject>& objects);

}  // namespace beamgrasp::sim
