// Which views need each object of a scene's model: the multi-view test of a phantom.
//
// A phantom is volume inside every view's cone where the cones of different objects cross: each
// of its lines of sight, in every view, also passes through a real object, so every pixel it
// projects to is explained by another object already. A real object has pixels that only it
// explains, in some view: at least the overview's, which sees every footprint from above. So an
// object is needed by a view when, there, enough of the silhouette's pixels lie in its projection
// and in no other object's (grown by a pixel or two, the models' rims being what they are). An
// object no view needs is a phantom, or an object hidden behind others from every side; one the
// laser never touched either is taken for a phantom (engine/scene/scene_objects.hpp).
#pragma once

#include <utility>
#include <vector>

#include "engine/core/camera.hpp"
#include "engine/core/mesh.hpp"
#include "engine/core/pose.hpp"
#include "engine/silhouette/silhouette.hpp"

namespace beamgrasp {

struct ViewSupportSettings {
  int others_grown_px = 2;   // the other objects' projections grown by this before they explain a pixel
  int min_sole_px = 25;      // pixels only the object explains, after an opening of one pixel, that make a view need it
  double min_sole_share = 0.02;  // ... and at least this share of the object's own projection in that view
};

struct ViewSupport {
  int views_needing = 0;  // views with enough pixels that only this object explains; -1: not tested
  long most_sole_px = 0;  // the most such pixels in one view
};

// One entry per object, in order. `views`: each silhouette's camera and camera_from_world.
// `tested`: the objects to test (empty: all); the others only explain pixels, and are drawn only
// in views where their box meets a tested one's. Each object is drawn as its projected facets
// (a ray cast over its box where a corner is not in front of the camera).
std::vector<ViewSupport> view_support(const std::vector<const TriangleMesh*>& objects,
                                      const std::vector<Silhouette>& silhouettes,
                                      const std::vector<std::pair<CameraModel, Pose>>& views,
                                      const ViewSupportSettings& settings = {}, const std::vector<char>& tested = {});

}  // namespace beamgrasp
