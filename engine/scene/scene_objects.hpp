// Several objects on the table: the model of the whole scene (the union of the objects' visual
// hulls, cut by the laser surface) separated into objects, each with the evidence that it is one.
//
// The carve of a scene holds every object the silhouettes hold, and can hold phantoms: volume
// inside every view's cone where the cones of different objects cross, with no object in it. The
// top view bounds a phantom to what lies over some object's footprint, and the laser cuts what
// stands above the surface it saw, so a phantom that survives both is one the laser never crossed.
// That is the evidence kept here: an object the laser stripe landed on is confirmed; one it never
// touched is ambiguous, planned around (an obstacle) but never planned on. Given the views, one
// the laser never touched and that no view needs either (engine/scene/view_support.hpp: every
// pixel it projects to is another object's) is a phantom, neither planned on nor around.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/capture.hpp"
#include "engine/core/mesh.hpp"
#include "engine/laser/laser.hpp"
#include "engine/scene/touching_split.hpp"
#include "engine/scene/view_support.hpp"

namespace beamgrasp {

struct SceneObjectSettings {
  // Pieces of the model closer than this are one object: a part modelled in pieces (a thin
  // strut carved through) stays whole. Objects laid closer than this are modelled as one.
  double join_gap_mm = 3.0;
  double min_volume_mm3 = 200.0;  // smaller pieces are carving debris, not objects
  double laser_near_mm = 3.0;     // a laser point this close to an object's surface lies on it
  int min_laser_points = 20;      // laser points on an object that confirm it
  // A piece the laser never touched whose bottom stands this far above the table rests on
  // nothing: volume no view's frame covered (a wide cube's corners), not an object. Dropped.
  double floating_mm = 4.0;
  // An object that is two touching, split at its top's height step or a narrow neck (engine/scene/touching_split.hpp).
  TouchSplitSettings touching;
};

// A scene's capture made ready for the model, whose cube is wider than its circle views' frames:
// - outside_image Keep: a view says nothing where its frame does not reach (an object at the
//   disc's edge may stand outside a circle view's frame);
// - the overview, which sees the whole disc from above, carves as one more view: what no circle
//   view covered is still bounded by it, and volume beside every object's footprint goes;
// - the cube lowered to 10 mm above the highest point the laser saw: nothing on the table stands
//   above it, and a wide cube's upper corners lie outside every circle view's frame.
void prepare_scene_capture(Capture& capture, const LaserExtractSettings& laser = {});

// The cube's top 10 mm above the highest point the capture's laser saw, no higher than full_top_mm
// (the cube's top before any lowering) and at least 10 mm above its floor: what
// prepare_scene_capture does to the height, done again when more laser frames join the capture
// (a sweep aimed at an object the first one missed may find it taller than the rest).
void fit_scene_top(Capture& capture, double full_top_mm, const LaserExtractSettings& laser = {});

enum class ObjectStatus { Confirmed, Ambiguous, Phantom };
const char* object_status_name(ObjectStatus s);  // "confirmed", "ambiguous", "phantom"

struct SceneObject {
  TriangleMesh mesh;                       // closed, world mm: the object's share of the model
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // its bounds
  double volume_mm3 = 0;
  int laser_points = 0;                    // laser surface points on it
  ObjectStatus status = ObjectStatus::Ambiguous;
  std::string evidence;                    // in words: what confirms it, or why it is in doubt
  bool split_from_neighbour = false;       // split from a piece it touched (touching_split.hpp)
  int views_needing = -1;                  // views that need it (view_support.hpp); -1: not tested (the laser confirmed it)
};

// The views a scene's model was carved from, for the phantom test: each silhouette with its
// camera and camera_from_world (ModelResult::silhouettes and ::view_poses).
struct SceneViews {
  const std::vector<Silhouette>* silhouettes = nullptr;
  const std::vector<std::pair<CameraModel, Pose>>* poses = nullptr;
  ViewSupportSettings support;
};

// The model's mesh separated into objects, largest first; debris under min_volume_mm3 dropped.
// Given the model's beams and solid (its combined BeamData), an object that is two touching is
// split in two (split_touching); without, pieces are only joined. Given the views, each
// object is tested for the views that need it, and one the laser did not confirm that no view
// needs is a phantom; without, such an object stays ambiguous.
std::vector<SceneObject> separate_objects(const TriangleMesh& model, const LaserSurface& laser,
                                          const SceneObjectSettings& settings = {}, const BeamModel* beams = nullptr,
                                          const BeamData* solid = nullptr, const SceneViews* views = nullptr);

// Points on the mesh's triangles no further than spacing_mm apart along each edge (the vertices
// included): what a box must not contain to be clear of the mesh, with large facets not skipped.
std::vector<Eigen::Vector3d> surface_samples(const TriangleMesh& mesh, double spacing_mm);

}  // namespace beamgrasp
