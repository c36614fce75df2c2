// Whether the chosen grasp's pads rest on observed surface, and when they do not, why not
//: what grasp.json's grasp.observation says.
//
// A pad is observed when at least min_laser_share of the surface under it is laser-observed
// (engine/observe/surface_evidence.hpp). When either pad of the chosen grasp is not, the verdict says what
// each pad rests on instead, whether any ranked grasp had both pads observed (and why it was not
// chosen), and what the caller did to look (the capture's views only, or the extra views taken).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/observe/surface_evidence.hpp"

namespace beamgrasp {

struct GraspObservation {
  double min_laser_share = 0.5;
  bool pads_observed = false;       // both pads of the chosen grasp at least min_laser_share
  double smaller_laser_share = 0;   // the chosen grasp's less observed pad
  int first_observed_rank = -1;     // the best ranked grasp with both pads observed; -1: none
  std::string why_not;              // empty when pads_observed
};

// ranked: both pads' evidence for every ranked grasp, best first (grasp_evidence); the chosen one is
// ranked[0]. looked: how the views were taken, one clause (e.g. "no extra views were taken
// (--views fixed)"), appended to why_not; may be empty.
GraspObservation judge_grasp_observation(const std::vector<std::array<EvidenceShares, 2>>& ranked,
                                         const std::string& looked, double min_laser_share = 0.5);

}  // namespace beamgrasp
