// Ray casting against triangle meshes with Embree 3.
//
// Debian's Embree is built with ray masks: every ray here sets mask = 0xFFFFFFFF, or it would hit
// nothing, silently. One Embree geometry per closed component, so that `inside` can count
// crossings per component (a union of touching solids, like the bracket's two plates, stays right).
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/core/mesh.hpp"

namespace beamgrasp {

struct RayHit {
  bool hit = false;
  double t = 0.0;                     // distance along the unit direction, mm
  Eigen::Vector3d normal{0, 0, 0};    // unit geometric normal, outward for outward-oriented meshes
  unsigned geometry = 0;              // which added component
  int tag = 0;                        // the tag given to add_mesh (a material, say)
};

// How thoroughly Embree builds the scene's hierarchy: the hits are the same, save which of two
// triangles a ray through their shared edge reports. Medium (Embree's default) for scenes built
// for one query batch: the planner's 12,000-facet surface took 15 ms to build at High and 3 at
// Medium, for a few hundred rays, and no other engine scene ran faster at High either (Low builds
// no faster than Medium here, about 5.5 M triangles a second: the planner now casts into the
// facets its pads can reach). High for the
// simulated camera, which casts millions of rays into one scene (and whose images stay those of
// the captures rendered before).
enum class BuildQuality { Medium, High };

class RayScene {
 public:
  explicit RayScene(BuildQuality quality = BuildQuality::Medium);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;
  RayScene(RayScene&&) noexcept;
  RayScene& operator=(RayScene&&) noexcept;

  // Adds each connected component of `mesh` as its own geometry; returns how many.
  int add_mesh(const TriangleMesh& mesh, int tag);
  // Must be called after the last add_mesh and before any query.
  void commit();

  // Closest hit along origin + t * dir (dir unit), t in (tnear, tfar). Thread-safe after commit.
  RayHit intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double tnear = 0.0,
                   double tfar = 1e30) const;
  bool occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double tnear,
                double tfar) const;
  // True when p lies inside any added closed component (crossing parity along a fixed ray),
  // counting only geometries whose tag equals `tag`, or all when tag < 0.
  bool inside(const Eigen::Vector3d& p, int tag = -1) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Splits a mesh into its vertex-connected components.
std::vector<TriangleMesh> connected_components(const TriangleMesh& mesh);

}  // namespace beamgrasp
