// How much wider than the part the model may be under each pad of a grasp: the first half of the
// width interval the pick judges a jaw stop against (robot/cycle/pick.hpp).
//
// A visual hull contains the part. Where a view sees a face edge-on, the hull's face is the part's;
// where none does, the hull's face is a cone face that touches the part along one line and leans
// away from it elsewhere. Seen along a face (2-D), the hull around a face of extent L between two
// cone faces whose normals are g apart is at most L / (cot a + cot b) out (a + b = g), at most
// L tan(g / 2) / 2. The paper's ring of 8 views sees faces edge-on every 22.5 degrees around the
// vertical, so a face leans at most 11.25 degrees from the nearest: 0.1 L at the worst. The laser,
// where it fell on the face, measured it: no excess there. So each pad's excess is
//   (1 - laser share under the pad) x excess_per_mm x L,
// L the patch's extent (the larger across the jaw and along the approach). Where the whole face
// under a pad is laser-observed, the interval is the model's stated error alone, as before.
// Measured over the household grid (robot/sim/household_set.hpp; 3 poses, 135 runs at 1 and 3
// times a real arm's errors), the excess beyond the stated error needed at most 0.046 L (a
// drill's handle, which its motor hides from the views above, at 3 times the errors); the pick
// takes 0.06 L, well inside the worst case, so that the interval still tells other surfaces apart.
#pragma once

#include <vector>

#include "engine/grasp/grasp.hpp"
#include "engine/laser/laser.hpp"
#include "engine/observe/surface_evidence.hpp"

namespace beamgrasp {

struct InwardExcessSettings {
  double excess_per_mm = 0.06;  // mm per mm of face: the hull's lean on a face no view sees edge-on (above)
  double largest_mm = 12.0;    // never more than this on one pad (the pick's lower bound stays a width)
};

// Sets each grasp's inward_excess (both pads) from the plan's surface and patches and the laser
// points: what the model saw under each pad, and how far its face extends.
void state_inward_excess(std::vector<Grasp>& grasps, const PlanResult& plan, const LaserSurface& laser,
                         const EvidenceSettings& evidence, const Gripper& gripper,
                         const InwardExcessSettings& settings = {});

}  // namespace beamgrasp
