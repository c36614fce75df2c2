// Next-best views: which extra silhouette views and laser sweeps would settle most of
// what the model has not observed, chosen greedily from candidates the arm can reach.
//
// What counts as unobserved: every facet of the model's surface that no laser point observes
// (engine/observe/surface_evidence.hpp), except the bottom on the table, which no camera above it sees.
// Such a facet is a guess bounded by silhouette cones (or not even that): the true surface lies at
// it or inside.
//
// What a candidate is expected to settle:
//  - A silhouette view can carve at a facet only where the facet lies on the view's rim: its line
//    of sight runs along the facet (|n . sight| <= rim_cos), and nothing the laser observed stands
//    on that line (observed material would keep the pixel inside the silhouette). And only if the
//    line is new for that facet: a silhouette tests the facet's tangent plane along its line of
//    sight, and a line within new_line_deg of one a view already tested it along (it lies on that
//    view's cone) repeats that test. Under the T-profile's flange the top view has tested the
//    hull's walls straight down, the 45-degree views at 45 degrees; a view from 10 degrees along
//    the flange tests them along a new line, and carves.
//  - A laser sweep observes a facet that faces its camera and its light at the frame whose light
//    plane passes through the facet, with neither line blocked by the model (a superset of the
//    true object, so this errs towards "blocked").
// Each facet counts its area, times near_grasp_weight within near_grasp_mm of a candidate grasp's
// contact (the surface a pad would rest on matters most).
// The volumetric gain (NextViewGain::Volume) counts volume instead: the model's
// unobserved volume as lattice points (model_points at volume_spacing_mm, those whose nearest facet
// is unobserved: engine/observe/surface_evidence.hpp). Each point was tested along the line of sight of
// every capture view whose image holds it, and survived. A silhouette view could carve a point when
// the point lies in its image, nothing the laser observed stands anywhere on its line, and the line
// is new (more than new_line_deg from every line that tested it). A sweep settles the points whose
// facet it lights. Each point counts its volume, times near_grasp_weight near a grasp's contact.
// Measured on 31 simulated captures (12 objects), its choice's IoU is on average 0.3-1 point above
// the rim gain's, but it loses where the rim gain wins (docs/results.md, "Next-best views", gives both), so the rim gain
// stays the default.
// The best grasp's pads first: a pad less than pad_laser_share laser-observed is a face the laser
// must light for the grasp to rest on observed surface, and the weighted gain alone seldom picks
// the one sweep that lights it (a vertical face is lit only by a sweep rolled towards it, and that
// sweep's gain elsewhere may be small). So for each such pad a sweep that would bring it to
// pad_laser_share is taken first, the shortest (fewest frames) that fits the budgets.
// Then greedy: the candidate with the largest expected gain is taken; what it settles (lines it
// adds, facets it lights) counts no more; repeat until max_extra are taken or the best gain falls
// under min_gain of the whole unobserved weight.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/capture.hpp"
#include "engine/core/mesh.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "engine/observe/surface_evidence.hpp"

namespace beamgrasp {

struct ViewCandidate {
  enum class Kind { Silhouette, LaserSweep };
  Kind kind = Kind::Silhouette;
  std::string name;
  // camera_from_world: one pose for a view; a sweep's frames in order, with the capture's laser
  // plane (fixed in the camera frame) at each.
  std::vector<Pose> poses;
};

// What a candidate's expected gain counts (see the header's comment): the unobserved surface on
// its rim (mm^2), or the unobserved volume its lines of sight could carve (mm^3).
enum class NextViewGain { RimFacets, Volume };

struct NextViewSettings {
  NextViewGain gain = NextViewGain::RimFacets;
  double volume_spacing_mm = 0;    // the volumetric gain's lattice of model points; 0: the beam size
  int max_extra = 6;               // views and sweeps taken at most
  double max_motion_s = 10.0;      // the arm's seconds they may add to the cycle (with motion_seconds)
  double min_gain = 0.03;          // stop when the best gain is under this share of the unobserved weight
  double rim_cos = 0.3;            // |n . sight| at most this: the facet lies on the view's rim
  double new_line_deg = 30.0;      // a line of sight this far from every line that tested a facet is new
  double facing_cos = 0.2;         // a lit facet faces the sweep's camera and light at least this much
  double table_mm = 1.5;           // facets this low, facing down, rest on the table
  double near_grasp_mm = 12.0;
  double near_grasp_weight = 3.0;
  double image_margin_px = 3.0;    // a facet projects at least this far inside the candidate's image
  double pad_laser_share = 0.5;    // a pad of the best grasp less laser-observed than this gets its sweep first
  EvidenceSettings evidence;       // the cone test's tolerances (beam size)
};

struct ChosenView {
  size_t candidate = 0;            // index into the candidates
  double gain = 0;                 // weighted mm^2 it is expected to settle
  double area = 0;                 // mm^2 of surface (mm^3 of volume) it is expected to settle, unweighted
  int for_pad = -1;                // the best grasp's pad (0, 1) it was taken to light; -1: by gain
};

// What the grasps ask of the views: the contact points of the best candidate grasps (their
// surroundings weigh more), and the facets under each pad of the best one (pad_facets in
// engine/observe/surface_evidence.hpp). Either may be empty.
struct GraspFocus {
  std::vector<Eigen::Vector3d> contacts;
  std::vector<std::vector<int>> pads;
};

struct NextViewPlan {
  NextViewGain gain = NextViewGain::RimFacets;  // what the gains below count (the settings')
  std::vector<ChosenView> chosen;  // in the order taken
  double unobserved_area = 0;      // mm^2 of surface neither laser-observed nor on the table (mm^3 of
                                   // the unobserved volume with NextViewGain::Volume)
  double unobserved_weight = 0;    // the same, weighted near the grasps
  std::vector<double> first_gains; // (candidates) each one's expected gain before any was taken
  double settled_weight = 0;       // what the chosen candidates are expected to settle, weighted
  double motion_s = 0;             // motion_seconds of the chosen: what they add (0 without it)
  int passed_over = 0;             // candidates passed over for their motion
  std::string stopped;             // why the choice ended: "budget", "gain under threshold", "no candidates"
};

// The arm's seconds to take these candidates (indices), in the order it would take them; throws
// (anything) when it cannot.
using MotionSeconds = std::function<double(const std::vector<size_t>&)>;

// surface: the model's surface and its evidence; silhouettes: one per capture view, as the model
// used them; focus: what the grasps ask for.
// motion_seconds, when given, prices each choice: a candidate that would take the total past
// max_motion_s (or that the arm cannot add) is passed over for the next best.
NextViewPlan choose_next_views(const TriangleMesh& surface, const SurfaceEvidence& evidence, const Capture& capture,
                               const std::vector<Silhouette>& silhouettes,
                               const GraspFocus& focus, const std::vector<ViewCandidate>& candidates,
                               const NextViewSettings& settings,
                               const MotionSeconds& motion_seconds = {});

}  // namespace beamgrasp
