// Do the planner's patches follow the object's faces? (synthetic captures: the truth is known.)
// Each flat face of the true object that a pad could rest on is sampled where some view saw it;
// each sample is given the patch of the model surface that lies over it along the face's normal;
// a face is "covered" by the patch that holds most of its seen samples.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/core/mesh.hpp"

namespace beamgrasp {

struct FaceCoverageSettings {
  double coplanar_deg = 0.5;     // true triangles within this of each other's normal, and
  double coplanar_mm = 0.05;     //   within this of each other's plane, form one face
  double pad_depth = 5.0;        // mm: a pad can rest on a face where a point lies this far inside
                                 //   it (a disc of half the 20 mm pad's width fits)
  double sample_step = 0.5;      // mm between samples on a face
  double table_clearance = 0.5;  // mm: samples lower than this touch the table and are not seen
  double max_offset = 3.0;       // mm the model surface over a sample may lie off the face
  double max_tilt_deg = 45.0;    // and how far its facet's normal may turn from the face's
};

struct FaceCoverage {
  Eigen::Vector3d normal{0, 0, 0};    // the face's outward unit normal, world
  Eigen::Vector3d centroid{0, 0, 0};  // of the whole face, world mm
  double area = 0;                    // mm^2, the whole face
  double seen_area = 0;               // mm^2 seen by some view (and off the table)
  int best_patch = -1;                // the patch over most of the seen area; -1 when none
  double covered = 0;                 // the share of seen_area that best_patch lies over
  int patches = 0;                    // how many patches lie over some of it
};

// truth_in_world: the true object placed in the world (outward triangles). surface and labels: the
// planner's smoothed surface and each triangle's patch (PlanResult::surface, ::labels). viewpoints:
// the camera centres that saw the object, world mm. Only faces a pad can rest on are returned, and
// of them only those some viewpoint saw.
std::vector<FaceCoverage> face_coverage(const TriangleMesh& truth_in_world, const TriangleMesh& surface,
                                        const std::vector<int>& labels,
                                        const std::vector<Eigen::Vector3d>& viewpoints,
                                        const FaceCoverageSettings& s = {});

}  // namespace beamgrasp
