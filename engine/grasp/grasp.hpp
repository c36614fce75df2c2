// III.B Planning a force-closure grasp for a parallel-jaw gripper: pairs of anti-parallel patches,
// their common projected area (the paper's DGSP), the jaw pose, and the checks a robotics engineer
// wants before closing on an object (opening, approach from above, collisions, force closure,
// robustness to pose error).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/mesh.hpp"
#include "engine/grasp/patches.hpp"
#include "engine/core/pose.hpp"
#include "engine/grasp/neighbours.hpp"

namespace beamgrasp {

// The gripper, defaults like the paper's Robohand RPL-4 with its fingers (mm).
struct Gripper {
  double max_opening = 60.0;      // jaw gap fully open
  double jaw_width = 20.0;        // pad extent along tool x
  double jaw_length = 20.0;       // pad extent back from the tip, along -z
  double finger_length = 45.0;    // finger extent back from the tip
  double finger_thickness = 5.0;  // along the closing axis
};

struct PlanSettings {
  PatchSettings patches;
  double min_patch_area = 25.0;   // mm^2: smaller patches are dropped (III.B step 2)
  double parallel_deg = 15.0;     // anti-parallel within this (step 6)
  double min_common_area = 10.0;  // mm^2: a pair with less has no grip
  double steepest_closing_deg = 75.0;  // closing axis at most this far from horizontal (approach from above)
  // The open fingers (at the grasp's approach opening, all the way in, and on the tip's slide along
  // the approach) and the closed ones keep table_clearance + table_error_mm above the table plane.
  double table_clearance = 1.0;   // mm
  double table_error_mm = 0.0;    // the table plane's stated error (Calibration::table_plane_rms_mm)
  // The part should pass between the open fingers with room each side: a grasp whose width is
  // within this much of the opening on each side ranks after every other (patch pairs, then pads),
  // taken only when nothing else was found. On a 60 mm opening, a 60 mm bar modelled 58 mm wide
  // (misregistration carves a model narrower than the part) takes its fingers down onto its ends;
  // at three times a real arm's errors a 60 mm hexagonal bar came out 55.5 mm long, hence 3 mm.
  double open_clearance = 3.0;    // mm each side
  double min_pad_overlap = 3.0;   // mm of each patch under the pads along the approach
  // Departure from the paper, which puts the jaw tip on the closing line: the pads' tip edge then
  // lies on the contacts, and on a curved part (a ball, an egg, a lying cylinder) the pads touch it
  // where its normal meets the closing axis, which may be past their tips. Squeezed on an edge the
  // part slips out (measured: a 30 mm ball and an egg dropped in the lift). So the tip goes this
  // share of the jaw length further along the approach, as far as the table and the model allow
  // (the deepest of the full seat, half of it, and none that passes the approach and pad checks);
  // the closing line, the contacts and the width stay where they were. 0: the paper's tip.
  double pad_seat = 0.5;
  double approach_offset = 60.0;  // mm back along the approach for the approach waypoint
  // When the fully open fingers cannot come in (on a low part whose closing axis tilts, the lower
  // finger of a 60 mm opening reaches under the table), the jaws open only to the planned width
  // plus this much on each side on the way in (Grasp::approach_opening). The model may be this
  // much narrower than the part (a real arm's misregistration, three times over, is 3-6 mm).
  double preshape_clearance = 10.0;  // mm
  double lift_height = 50.0;      // mm up for the lift waypoint
  double friction = 0.5;          // Coulomb coefficient for force closure
  // Force closure judged with the patches' area-weighted normals (true), or with the normals of the
  // facets the closing line meets (false). A pad rests on a patch, not on one facet, and on a part
  // a beam or two thick the facets' normals are 20-25 degrees off where the patch's average is not.
  bool closure_on_patch_normals = true;
  int robustness_trials = 200;    // seeded random pose perturbations
  double perturb_mm = 2.0, perturb_deg = 2.0;
  unsigned seed = 1;
  int top_k = 1;                  // accepted grasps to return, best first
  double pad_stop_tolerance = 3.0;  // mm the pads' stop on the model may differ from the patches' width (the pick's tolerance)
  bool pad_fallback = true;       // fill up to top_k with grasps found by closing the pads on the model
  // Observed surface ranks higher, where plan_grasp is told which facets the laser observed: each
  // patch then carries its laser share, and pairs rank by common area x (1 + observed_weight x the
  // smaller laser share of the two), so a pair both of whose patches were observed counts
  // (1 + observed_weight) times its area. 0 ranks by area alone, as the paper does.
  double observed_weight = 0.0;
  // Departure from the paper: the pads hold the part's weight by friction, and about the closing
  // axis only by their torsional friction, a fraction of a pad's size times the grip. So pairs
  // rank by area x (1 + (lever / gravity_lever_scale_mm)^2)^-1, the lever being the arm of the
  // weight's torque about the closing line (Grasp::gravity_lever_mm): a heavy part held far from its
  // centre of mass turns in the jaws (docs/results.md, "Household shapes"). 0: by area alone.
  double gravity_lever_scale_mm = 10.0;
};

// How far above the table plane every finger stays: the clearance plus the plane's stated error.
inline double table_margin(const PlanSettings& s) { return s.table_clearance + s.table_error_mm; }

struct Contact {
  Eigen::Vector3d point;          // where the closing line meets the patch, world mm
  Eigen::Vector3d normal;         // outward surface normal there (the facet's)
  Eigen::Vector3d centroid;       // the patch's centroid
  Eigen::Vector3d patch_normal;   // the patch's area-weighted normal
  double area = 0;                // the patch's area, mm^2
  int patch = -1;
};

struct Grasp {
  Pose world_from_tool = Pose::Identity();  // origin at the jaw tip centre, z approach, y closing
  double width = 0;               // between the two contacts along y, mm
  Contact contacts[2];
  double common_area = 0;         // mm^2
  bool force_closure = false;
  double robustness = 0;          // fraction of perturbed poses still in force closure
  // The jaw gap on the way in, mm; 0: the gripper's max_opening (see opening_on_approach).
  double approach_opening = 0;
  // How far the true surface may lie inside the model under each pad, mm, beyond the model's stated
  // error: a visual hull contains the part, and is wider where no view sees a face edge-on
  // (engine/observe/inward_excess.hpp). The pick accepts a jaw stop down to width minus both.
  double inward_excess[2] = {0, 0};
  // The arm of the weight's torque about the closing line, mm: the model's volume centroid's offset
  // from the line through the contacts, along closing axis x up (horizontal and across the axis).
  double gravity_lever_mm = 0;
};

// The gap the jaws open to for the approach and the descent to the grasp pose.
double opening_on_approach(const Grasp& g, const Gripper& gripper);

// Why a candidate pair was rejected, checked in this order. Code branches on the value; the text
// (rejection_text) is for people and for grasp.json's candidates.rejected.
enum class RejectReason {
  SmallCommonArea,         // under PlanSettings::min_common_area
  SteepClosingAxis,        // steeper than PlanSettings::steepest_closing_deg
  ClosingLineMissesPatch,  // within a pad's half width of the centroids' midpoint
  LittlePatchUnderPads,    // under PlanSettings::min_pad_overlap of a patch under the pads
  WiderThanOpening,
  ContactsOutOfOrder,      // along the closing axis
  NoForceClosure,
  FingersHitTable,         // the open fingers along the approach
  FingersHitObject,
  PadsMeetElsewhere,       // closing from fully open, the pads stop off the planned width
  NeighbourInTheWay,       // the open fingers or the closing span meet another object (Neighbours)
};
const char* rejection_text(RejectReason reason);
// Whether the open fingers, not the pair, were at fault (a narrower opening may pass).
inline bool fingers_hit(RejectReason r) {
  return r == RejectReason::FingersHitTable || r == RejectReason::FingersHitObject || r == RejectReason::NeighbourInTheWay;
}

struct PlanResult {
  TriangleMesh surface;           // the smoothed model surface the patches live on
  std::vector<int> labels;        // (nt) patch of each facet
  std::vector<Patch> patches;
  std::vector<Grasp> grasps;      // accepted, best first (at most top_k)
  int pairs = 0;                  // anti-parallel candidate pairs examined
  std::map<RejectReason, int> rejected;  // count by reason
  struct Rejection {
    int patch_a, patch_b;
    double common_area;           // mm^2
    RejectReason reason;
  };
  std::vector<Rejection> rejections;    // every rejected candidate, in the order examined
  std::string reason;             // why nothing was found (empty when found)
  std::map<std::string, int> pad_rejected;  // the pads' candidates rejected, by reason
  int pad_grasps = 0;             // of `grasps`, how many came from closing the pads on the model
  int tight_grasps = 0;           // of `grasps`, the last this many leave the open fingers no room (fills_open_jaws)
  std::optional<Eigen::Vector3d> mass_centre;  // the model's volume centroid (nullopt: not a closed solid)
};

// The arm of the part's weight about the closing line through `on_line` along `y` (unit): the
// offset of `mass_centre` along y x up, mm (its length is the sine of the axis' elevation, so a
// vertical axis has none). 0 without a centre.
double gravity_lever(const std::optional<Eigen::Vector3d>& mass_centre, const Eigen::Vector3d& on_line,
                     const Eigen::Vector3d& y);

// Plans on the model's closed surface mesh (world mm). Never throws for "no grasp": see reason.
// facet_observed: per facet of the model, whether the laser observed it (laser_observed,
// engine/observe/surface_evidence.hpp); empty: not known, and pairs rank by area alone.
// neighbours: other objects on the table the fingers must clear (engine/grasp/neighbours.hpp);
// null: the model is alone.
PlanResult plan_grasp(const TriangleMesh& model, const Gripper& gripper, const PlanSettings& settings,
                      const std::vector<char>& facet_observed = {}, const Neighbours* neighbours = nullptr);

// Whether the grasp's width leaves the open fingers less than settings.open_clearance beside the
// part on each side (plan_grasp ranks such grasps last).
bool fills_open_jaws(const Grasp& g, const Gripper& gripper, const PlanSettings& settings);

// Force closure of two soft-finger contacts (Nguyen): the line between the contacts lies inside
// both friction cones (half-angle atan(mu)) about the inward normals.
bool two_contact_force_closure(const Eigen::Vector3d& p0, const Eigen::Vector3d& n0, const Eigen::Vector3d& p1,
                               const Eigen::Vector3d& n1, double mu);

// The approach, grasp and lift poses and their jaw openings (grasp-format.md).
struct Waypoint {
  std::string name;
  Pose world_from_tool;
  double opening;
};
std::vector<Waypoint> grasp_waypoints(const Grasp& g, const Gripper& gripper, const PlanSettings& s);

// The two open fingers as boxes in the tool frame: centre and half extents.
struct Box {
  Eigen::Vector3d centre, half;
};
// Corner k (0..7) of the box: bit 0 picks +x, bit 1 +y, bit 2 +z (else the minus side).
inline Eigen::Vector3d corner(const Box& b, int k) {
  return b.centre + Eigen::Vector3d(k & 1 ? b.half.x() : -b.half.x(), k & 2 ? b.half.y() : -b.half.y(),
                                    k & 4 ? b.half.z() : -b.half.z());
}
std::vector<Box> finger_boxes(const Gripper& gripper, double opening);

}  // namespace beamgrasp
