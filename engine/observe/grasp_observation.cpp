#include "engine/observe/grasp_observation.hpp"

#include <algorithm>
#include <cmath>

namespace beamgrasp {

namespace {

std::string percent(double share) { return std::to_string(int(std::lround(100.0 * share))) + "%"; }

// "contact 1 is 37% laser-observed (63% only bounded by silhouettes, 0% never tested)".
std::string what_it_rests_on(int side, const EvidenceShares& pad) {
  const std::string name = "contact " + std::to_string(side);
  if (pad.area <= 0) return name + " has no model surface under its pad";
  return name + " is " + percent(pad.laser) + " laser-observed (" + percent(pad.silhouette) +
         " only bounded by silhouettes, " + percent(pad.none) + " never tested)";
}

}  // namespace

GraspObservation judge_grasp_observation(const std::vector<std::array<EvidenceShares, 2>>& ranked,
                                         const std::string& looked, double min_laser_share) {
  GraspObservation o;
  o.min_laser_share = min_laser_share;
  if (ranked.empty()) {
    o.why_not = "no grasp was judged";
    return o;
  }
  auto observed = [&](const std::array<EvidenceShares, 2>& pads) {
    return pads[0].area > 0 && pads[1].area > 0 && pads[0].laser >= min_laser_share &&
           pads[1].laser >= min_laser_share;
  };
  for (size_t k = 0; k < ranked.size() && o.first_observed_rank < 0; ++k)
    if (observed(ranked[k])) o.first_observed_rank = int(k);
  const auto& chosen = ranked.front();
  o.smaller_laser_share = std::min(chosen[0].area > 0 ? chosen[0].laser : 0.0, chosen[1].area > 0 ? chosen[1].laser : 0.0);
  o.pads_observed = o.first_observed_rank == 0;
  if (o.pads_observed) return o;
  std::string why;
  for (int side = 0; side < 2; ++side) {
    const EvidenceShares& pad = chosen[size_t(side)];
    if (pad.area > 0 && pad.laser >= min_laser_share) continue;
    if (!why.empty()) why += "; ";
    why += what_it_rests_on(side, pad);
  }
  why += "; ";
  if (o.first_observed_rank < 0 && ranked.size() == 1)
    why += "it is the only grasp the plan found";
  else if (o.first_observed_rank < 0)
    why += "none of the " + std::to_string(ranked.size()) + " ranked grasps has both pads " +
           percent(min_laser_share) + " laser-observed";
  else
    why += "ranked grasp " + std::to_string(o.first_observed_rank) +
           " has both pads observed but ranks lower (the plan ranks by common projected area, times "
           "1 + w x the smaller laser share when it weighs observation)";
  if (!looked.empty()) why += "; " + looked;
  o.why_not = why;
  return o;
}

}  // namespace beamgrasp
