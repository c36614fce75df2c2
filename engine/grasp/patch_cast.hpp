// Lines cast on a patch's facets: the closing line of a grasp meets each planned patch where the
// jaws will touch it (engine/grasp/grasp.cpp). One cast tests every facet; many casts along one direction
// (the search for a closing line that meets both patches) bin the facets along it first.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "engine/core/mesh.hpp"
#include "engine/grasp/patches.hpp"

namespace beamgrasp {

struct PatchHit {
  double t;   // along the direction cast
  int facet;
};

// Moller-Trumbore against one facet: the hit's distance along d, or nothing.
std::optional<double> cast_on_facet(const TriangleMesh& mesh, int facet, const Eigen::Vector3d& o, const Eigen::Vector3d& d);

// The specification: every facet of the patch in its order, the nearest hit with t > 0 (the first
// of equal distances).
std::optional<PatchHit> cast_on_patch(const TriangleMesh& mesh, const Patch& patch, const Eigen::Vector3d& o,
                                      const Eigen::Vector3d& d);

// A patch's facets binned by their projection along one direction y, for many casts along +y or
// -y: a line along y meets a facet only where the facet's projection holds the line's, so a cast
// tests only the facets whose projected box (1e-6 mm wider, for the rounding of either test) holds
// the origin's projection, in the patch's order. The same hit as cast_on_patch, for any origin.
class PatchAlongAxis {
 public:
  PatchAlongAxis(const TriangleMesh& mesh, const Patch& patch, const Eigen::Vector3d& y);
  // d must be y or -y.
  std::optional<PatchHit> cast(const TriangleMesh& mesh, const Eigen::Vector3d& o, const Eigen::Vector3d& d) const;

 private:
  static constexpr double kSlack = 1e-6;  // mm
  int column(double pu) const;
  int row(double pw) const;
  Eigen::Vector3d u_, w_;  // the projection's axes, across y
  Eigen::Vector2d lo_;
  double cell_ = 1.0;
  int nu_ = 1, nw_ = 1;
  std::vector<int> first_, facets_;  // cell c's facets: facets_[first_[c] .. first_[c + 1])
};

}  // namespace beamgrasp
