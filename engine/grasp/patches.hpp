// III.A Potential grasping surfaces: facets of the model's surface grouped into nearly flat patches.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/core/mesh.hpp"

namespace beamgrasp {

struct PatchSettings {
  double flatness_deg = 12.0;   // a facet joins when its normal is within this of the seed's
  double distance_tol = 2.0;    // mm: and its plane within this of the seed's plane
  bool connected = true;        // grow across neighbouring facets only (false: the paper's grouping)
  int smoothing_iterations = 10; // Taubin smoothing of the beam-grid surface before grouping
  // Connected grouping only (the paper's grouping uses none of these):
  int normal_filter_iterations = 8;   // bilateral filtering of the facet normals the joins compare
  double normal_filter_sigma_deg = 20; // normals further apart than this barely average (edges stay)
  bool merge = true;            // adjacent patches whose planes agree become one
  // A fringe (a patch beside one absorb_ratio times its area, or under absorb_area itself) joins
  // the neighbour whose plane it fits best: within absorb_deg of it and distance_tol of its plane.
  double absorb_area = 25.0;    // mm^2
  double absorb_ratio = 4.0;
  double absorb_deg = 25.0;
};

struct Facets {
  std::vector<Eigen::Vector3d> normal;    // (nt), unit, outward
  std::vector<double> offset;             // (nt), mm: n . p of the facet's plane
  std::vector<double> area;               // (nt), mm^2
  std::vector<Eigen::Vector3d> centroid;  // (nt), mm
};

struct Patch {
  std::vector<int> facets;      // triangle indices into the surface mesh
  double area = 0;              // mm^2
  Eigen::Vector3d normal{0, 0, 0};    // area-weighted mean of the facets' normals, unit
  Eigen::Vector3d centroid{0, 0, 0};  // area-weighted, mm
  double laser_share = 0;       // share of the area the laser observed (when the planner was told)
};

// Taubin (lambda | mu) smoothing: removes the beam grid's staircase without shrinking the surface.
TriangleMesh smooth_surface(const TriangleMesh& mesh, int iterations);

Facets facet_geometry(const TriangleMesh& mesh);

// Labels (nt) of the patches; returns the number of patches.
int group_facets(const TriangleMesh& mesh, const Facets& facets, const PatchSettings& s, std::vector<int>& labels);

// The growth's seed order: the indices of `area` (each >= 0) largest first, ties in index order,
// as sorting the pairs (-area, index) gives them (a radix sort on the areas' bits).
std::vector<int> largest_first(const std::vector<double>& area);

std::vector<Patch> make_patches(const Facets& facets, const std::vector<int>& labels, int count);

}  // namespace beamgrasp
