// Registering the views to each other before carving (a departure from the paper, which trusts the
// robot's poses). Every view's camera pose comes from the arm's joints and the hand-eye
// calibration; an error in either moves a view's silhouette against the others', and carving by
// the intersection of all of them then eats the model from every side: at three times a real arm's
// errors a 10 mm cube carved to 13% of its volume and no grasp was found.
//
// Two measures of agreement, one to search with and one to judge by:
// - the volume the views carve together: every misregistration carves more, and it moves
//   continuously with the poses (the contour carve, kernels/contour_carve.hpp), so a pattern
//   search (steps halving from coarse to fine) climbs it from far off. But the largest hull is not
//   always the true one: a view moved off its object can cover more of the others' excess than it
//   loses (from exact poses of a rendered box it walked 1.6 mm away, and the model lost 0.07 IoU);
// - silhouette coherence (after Hernandez, Schmitt and Cipolla, "Silhouette coherence for camera
//   calibration under circular motion", PAMI 2007): with the right poses the hull the other views
//   carve, seen from view k, covers view k's silhouette, since it contains the object. The RMS
//   distance of view k's boundary outside that projection (a distance transform), averaged over
//   the views, is 0 for agreeing views and exact masks. It costs a mesh and a ray cast per view,
//   too much to search with, and is flat wherever the others' hull has room to spare.
// So the volume finds the shifts and coherence decides whether to keep them:
// 1. one translation in the camera frame, across its optical axis, common to every view: a
//    hand-eye error is fixed in the camera frame, so it moves every image alike (a rotation
//    error of the calibration, at the object's range, moves them by about the same shift);
// 2. then each view's own shift (the arm's error for that move), within a smaller bound, each
//    chosen against the model the other views carve;
// 3. those own shifts less any part that is a move of the whole scene (the world moved by w, seen
//    in each camera, carves the same hull): it would only move the model and the grasp;
// 4. all kept only when the views' incoherence falls.
// The laser frames, taken with the same camera on the same wrist, take the common shift.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/carve/beam_volume.hpp"
#include "engine/core/capture.hpp"
#include "engine/silhouette/silhouette.hpp"

namespace beamgrasp {

struct RegistrationSettings {
  bool enabled = false;
  double common_range_mm = 4.0;    // the common shift's bound, each way
  double common_step_mm = 1.0;     // its first step
  double per_view_range_mm = 1.5;  // each view's own shift beyond the common one, each way
  double per_view_step_mm = 0.5;
  double finest_step_mm = 0.05;    // the search stops below this
  int per_view_passes = 2;         // rounds over the views
  double min_gain = 1e-3;          // a step must carve this share more volume to be taken
  double max_shift_px = 10.0;      // incoherence: a boundary point counts at most this far outside
  // The corrections are kept when incoherence falls by min_coherence_gain_px and to under
  // max_incoherence_ratio of what it was. Measured: misregistered views 4-9 px -> 0.8-2.9 px; exact
  // poses of a rendered box 1.34 -> 1.18 px after a 1.6 mm walk that cost 0.03 IoU (refused); the
  // Middlebury dino's gantry poses 3.27 -> 3.34 px (refused).
  double min_coherence_gain_px = 0.05;
  double max_incoherence_ratio = 0.75;
  // Views that agree at least this well as given (incoherence, px) are refused without a search:
  // 0 searches always. The cycle's --register-views auto sets it (robot/cycle/run_cycle.hpp).
  double min_incoherence_px = 0;
  // The silhouettes' margin (px) to carve with when the shifts are refused; negative: the model
  // settings' own. The shifts are found on silhouettes as extracted; views left as the arm placed
  // them need the margin that absorbs their misregistration.
  int refused_margin_px = -1;
};

struct ViewRegistration {
  bool accepted = false;                                // else every shift below is zero
  Eigen::Vector2d common_mm = Eigen::Vector2d::Zero();  // camera-frame x, y: the views' mean shift
  std::vector<Eigen::Vector2d> view_mm;                 // each view's own, beyond the common one
  Eigen::Vector2d laser_mm = Eigen::Vector2d::Zero();   // every laser frame's (the common one)
  double volume_before_mm3 = 0, volume_after_mm3 = 0;   // the views' carved volume, as given and as found
  // Mean over the views of the RMS distance (px) their silhouette boundary stands outside the hull
  // the other views carve, seen from them: as given, and with the shifts found.
  double incoherence_before_px = 0, incoherence_after_px = 0;
  double ms = 0;
};

// The corrections for `capture`'s views, from their silhouettes (extract_silhouettes) carved at
// `beams`. The capture is not changed (apply_registration does it).
ViewRegistration register_views(const Capture& capture, const std::vector<Silhouette>& silhouettes,
                                const BeamModel& beams, const CarveSettings& carve, const RegistrationSettings& s);

// camera_from_world of every view (common_mm + view_mm) and laser frame (laser_mm) moved by the
// corrections: the camera's point p becomes p + (shift, 0), i.e. the translation column gains it.
void apply_registration(Capture& capture, const ViewRegistration& r);

// The same shift applied to one pose.
Pose shifted_in_camera(const Pose& camera_from_world, const Eigen::Vector2d& shift_mm);

}  // namespace beamgrasp
