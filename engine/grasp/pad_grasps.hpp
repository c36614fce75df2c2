// Grasps found by closing the jaw pads on the model itself, for when the paper's patch pairs give
// too few: a model whose faces break into small patches (a gear's teeth, a star's points, a thin
// plate's edges at 2 mm beams, a face roughened by the beam grid) still has two sides that the
// pads meet. Departure from the paper, which plans on patch pairs only.
//
// Method: from above, for closing axes every 10 degrees about the vertical and across and along the
// footprint's smallest enclosing rectangle, tip positions across
// the model (offsets along the jaws' width) and tip heights from the table up, each pad is a 7 x 13
// grid of rays cast along the closing axis onto the model (Embree); a jaw stops where its first
// ray hits, and the rays within 0.5 mm of that are its contact. A candidate needs contact on both
// jaws (at least min_pad_rays each), a width within the opening, force closure of the two mean
// contacts (point and normal), and an approach clear of the table and the model. It scores by the
// smaller contact area; near-duplicates (same axis, and tips under 5 mm apart or both contacts
// within 1 mm) are skipped.
#pragma once

#include <optional>

#include <map>
#include <string>
#include <vector>

#include "engine/grasp/grasp.hpp"
#include "engine/core/raycast.hpp"

namespace beamgrasp {

struct PadGraspSettings {
  double axis_step_deg = 10.0;    // closing axes about the vertical
  double offset_step_mm = 3.0;    // tip offsets along the jaws' width, both ways from the centre
  int offsets = 7;                // each way
  double height_step_mm = 5.0;    // tip heights above the lowest the table allows
  int heights = 6;
  int min_pad_rays = 6;           // of the 91 on a pad (6 is about 25 mm^2 on a 20 x 20 pad)
  double contact_band_mm = 0.75;  // rays hitting this close to the first are in contact (a beam model's roughness)
};

// Up to `wanted` grasps, best first, in the same form as plan_grasp's (contacts' patch = -1;
// common_area is the smaller pad contact area). Rejection reasons are counted into `rejected`.
// `surface`: what the pads close on (plan_grasp passes the Taubin-smoothed surface: the beam grid's
// steps would scatter the first hits); `model`: what the approach must clear.
// `neighbours` (may be null): other objects the fingers must clear.
std::vector<Grasp> pad_contact_grasps(const TriangleMesh& surface, const TriangleMesh& model, const Gripper& gripper,
                                      const PlanSettings& plan,
                                      const PadGraspSettings& settings, int wanted,
                                      std::map<std::string, int>& rejected, const Neighbours* neighbours = nullptr);

// Where the pads, closing from fully open at `grasp_pose`, first meet the model: the width the
// jaws would stop at (0 when a pad meets nothing). `scene` holds the model.
double pad_stop_width(const RayScene& scene, const Pose& grasp_pose, const Gripper& gripper);

// Whether the open fingers along the approach hit the table or the model (the check plan_grasp
// makes): the reason, or nothing when they clear both.
std::optional<RejectReason> approach_blocked(const TriangleMesh& model, const Pose& grasp_pose, const Gripper& gripper,
                                             const PlanSettings& settings);

}  // namespace beamgrasp
