// What each part of the model's surface rests on (the first step of next-best views). A facet is
//   laser:      within a tolerance of a laser point and facing the camera that saw it: observed;
//   silhouette: on some view's silhouette cone (it projects onto that view's silhouette boundary,
//               within a beam's width in pixels, and its normal is across that view's line of
//               sight): an upper bound, the true surface at it or inside;
//   none:       neither (the hull between cones, the bottom on the table): never tested.
// A grasp's pads are judged by the evidence of the surface under them.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/core/capture.hpp"
#include "engine/grasp/grasp.hpp"
#include "engine/laser/laser.hpp"
#include "engine/core/mesh.hpp"
#include "engine/grasp/patches.hpp"
#include "engine/silhouette/silhouette.hpp"

namespace beamgrasp {

enum class Evidence : std::uint8_t { None = 0, Silhouette = 1, Laser = 2 };

struct EvidenceSettings {
  double laser_mm = 0;          // a laser point this near a facet's centroid observes it; 0: the beam size
  double beam_size = 2.0;       // mm: how far the meshed surface may lie from what carved it
  double boundary_px = 1.0;     // px beyond a beam's width that a cone facet may project off the boundary
  double across_cos = 0.7;      // |n . line of sight| at most this for a facet on a view's cone
};

// Which views' silhouette cones a surface point lies on: each view's distance to its silhouette
// boundary, prepared once. A point c with outward normal n is on view i's cone when its line of
// sight from that view is across n (|n . sight| <= across_cos) and it projects within a beam's
// width in pixels (plus settings.boundary_px) of the boundary.
class ViewCones {
 public:
  ViewCones(const Capture& capture, const std::vector<Silhouette>& silhouettes, const EvidenceSettings& settings);
  size_t views() const { return distance_.size(); }
  // sight_out, when given, receives the unit line of sight from view i's camera to c.
  bool on_cone(size_t i, const Eigen::Vector3d& c, const Eigen::Vector3d& n, double across_cos,
               Eigen::Vector3d* sight_out = nullptr) const;

 private:
  const Capture* capture_;
  EvidenceSettings settings_;
  std::vector<cv::Mat> distance_;  // (views) px to the boundary, empty for a view without silhouette
};

// Area shares (sum 1 where there is any area).
struct EvidenceShares {
  double laser = 0, silhouette = 0, none = 0;
  double area = 0;  // mm^2 judged
};

struct SurfaceEvidence {
  std::vector<Evidence> facets;  // (nt) of the surface
  EvidenceShares whole;
};

// surface: the model's surface (the mesh, or the planner's smoothed copy: the same triangles).
// silhouettes: one per capture view, as the model used them.
SurfaceEvidence surface_evidence(const TriangleMesh& surface, const Capture& capture,
                                 const std::vector<Silhouette>& silhouettes, const LaserSurface& laser,
                                 const EvidenceSettings& settings);

// A point of the model's inside and the facet nearest it.
struct ModelPoint {
  Eigen::Vector3d p;
  int facet = -1;               // the nearest facet (by centroid)
};
// The lattice points inside the surface (a lattice at `spacing` mm over its box, at cell centres),
// each with its nearest facet, in lattice order (z slowest).
std::vector<ModelPoint> model_points(const TriangleMesh& surface, double spacing);

// The model's unobserved volume: the part of its volume nearer to unobserved surface than to
// observed. Each point of the model's inside (a lattice at `spacing` mm) goes to its nearest facet
// (the surface's Voronoi partition of the volume, so a solid's inside is shared among its faces and
// none of it counts twice); it is unobserved when that facet is not laser-observed and is not the
// bottom resting on the table (lower than table_mm, facing down: the table stands there). A
// silhouette facet's share is where the true surface may lie further in: hull that nothing tested.
struct UnobservedVolume {
  double volume_mm3 = 0;        // the model's volume, as the lattice counts it
  double unobserved_mm3 = 0;
};
UnobservedVolume unobserved_volume(const TriangleMesh& surface, const SurfaceEvidence& evidence, double spacing,
                                   double table_mm = 1.5);

// Whether the laser observed each of the facets `which` (the laser test of surface_evidence alone,
// without the views' cones: cheap enough for the planner's few pads).
std::vector<char> laser_observes(const Facets& facets, const std::vector<int>& which, const LaserSurface& laser,
                                 const EvidenceSettings& settings);

// Per facet, whether the laser observed it: what plan_grasp's facet_observed takes.
std::vector<char> laser_observed(const SurfaceEvidence& evidence);
// Per facet of `facets` (the surface's facet_geometry), whether it is unobserved surface: not
// laser-observed, and not the bottom resting on the table (lower than table_mm, facing down: no
// camera above the table sees it, and the table stands there). The one definition that the
// unobserved volume and the next-best views (engine/observe/next_views.hpp) share.
std::vector<char> unobserved_facets(const Facets& facets, const SurfaceEvidence& evidence, double table_mm);

// The evidence of the surface under one pad of a grasp: facets whose centroid lies in the pad's
// rectangle (jaw_width across, jaw_length back from the tip), within `depth_mm` of the contact
// along the closing axis, facing that jaw. side 0 or 1, as the grasp's contacts. `facets`: the
// surface's facet_geometry (engine/grasp/patches.hpp), computed once for all pads.
EvidenceShares pad_evidence(const Facets& facets, const SurfaceEvidence& evidence, const Grasp& grasp,
                            const Gripper& gripper, int side, double depth_mm = 3.0);
// The facets pad_evidence judges: those under the pad on `side`.
std::vector<int> pad_facets(const Facets& facets, const Grasp& grasp, const Gripper& gripper, int side,
                            double depth_mm = 3.0);

// Both pads of every grasp, in order (what grasp.json's contacts carry).
std::vector<std::array<EvidenceShares, 2>> grasp_evidence(const TriangleMesh& surface, const SurfaceEvidence& evidence,
                                                          const std::vector<Grasp>& grasps, const Gripper& gripper);

}  // namespace beamgrasp
