// II.G, full mode: carve only what the laser proves empty.
//
// Two proofs, each per laser frame:
//  - Line of sight: a pixel on the stripe saw lit surface at the triangulated depth, so its ray is
//    empty from the camera up to that depth. A point X is proven empty by frame f when it projects
//    (with the lens distortion) onto a lit pixel of a stripe column (inside the peak's lit run, so
//    not across a depth jump, and within `band_px` rows of the peak)
//    and lies more than `margin` + `depth_per_px` * |rows off the peak| closer to the camera than
//    the lit point (off the peak the pixel saw a neighbouring part of the lit surface).
//  - Light path (when the capture gives origin_in_camera): the light fanned out from the laser's
//    origin, inside its plane, to every lit point. X is proven empty when it lies within
//    `sheet_half_width` of the light plane and more than `margin` closer to the origin than the lit
//    profile at its angle, interpolated between two lit points that are neighbours (angle gap at
//    most `max_angle_gap`, range jump at most `max_range_jump`).
//  - Between two sheets (neighbouring frames of the sweep, their light planes parallel and at most
//    `max_sheet_gap` apart): X lies between the planes, and its foot on each plane is proven empty
//    by that plane's light path, where the two lit profiles there agree within `max_range_jump`.
//    The sheets are 1 mm apart and the beams 2 mm: without this the space just above a lit top
//    between two sheets stays unproven, and every flat top stood a beam too high. What it assumes
//    is what the range jump assumes within one sheet: nothing thinner than the gap stands between
//    two sheets that lit the same surface (a wall between them lights the next sheet higher, and
//    the profiles disagree).
// Beams are then carved as the silhouettes carve them: the beam's fixed lattice, bisection to
// refine_tol on the proof, intervals split where a proof holds. Table points count: the space above
// a lit table is empty too. Where the laser saw nothing, nothing is carved.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/carve/beam_volume.hpp"
#include "engine/core/capture.hpp"
#include "engine/laser/laser.hpp"
#include "engine/laser/laser_evidence.hpp"
#include "kernels/dispatch.hpp"

namespace beamgrasp {

struct LaserCarveSettings {
  double margin = 0.5;            // mm kept in front of every lit point
  double band_px = 2.5;           // rows either side of a column's peak: still lit (the rig's run is +-3 px)
  double depth_per_px = 1.0;      // mm of extra margin per row off the peak: the surface there may
                                  // be closer by up to this (a surface seen at 13 degrees grazing)
  double sheet_half_width = 0.1;  // mm: a point off the sheet's middle may be beside a wall the middle missed
  double max_angle_gap = 0.004;   // rad between neighbouring lit points of one frame
  double max_range_jump = 1.5;    // mm between neighbouring lit points of one frame (or of two sheets)
  double max_sheet_gap = 1.5;     // mm between two sheets whose light paths prove the space between
  double refine_tol = 0.02;       // mm
  // The projection kernel's variant (BEAMGRASP_KERNELS forces one); all give identical beams.
  const kernels::KernelSet* kernels = &kernels::active_kernels();
};

// True when some frame proves the world point p empty (testing the frames p's culling cell lists).
bool laser_proves_empty(const LaserEvidence& e, const LaserCarveSettings& s, const Eigen::Vector3d& p);
// The specification laser_proves_empty must equal: every frame tested.
bool laser_proves_empty_ref(const LaserEvidence& e, const LaserCarveSettings& s, const Eigen::Vector3d& p);

// What the laser frames have proven of a silhouette model's lattice points, frame by frame as they
// arrive: the lattice points inside the model's intervals (over each beam's span from its first
// interval to its last), each either still open or proven empty. Proving is the cost of the laser
// carve; done as the frames come, only the last frame's share and the ends' refinement wait for
// the sweep to end. Proven in any batches, in any order, the points come out the same: each
// frame's own proofs are tested when it is proven, and each pair of neighbouring sheets when the
// second of the two is.
class LaserProofs {
 public:
  // The lattice points of `silhouette_model` (which the laser carve will carve: it must not change
  // before carve()). m: the beams every call is given.
  LaserProofs(const BeamModel& m, const BeamData& silhouette_model);
  // Tests the open points against frames `added` (prepared and linked; none proven before): every
  // proof of each, and the between-sheets proof of each linked pair one of them completes. Returns
  // the number of (point, frame) tests.
  long prove(const BeamModel& m, const LaserEvidence& e, const LaserCarveSettings& s, const std::vector<int>& added);
  // Carves d (the silhouette model given to the constructor) where the points are proven empty,
  // each boundary refined by bisection on laser_proves_empty (so e.cell_frames must be indexed);
  // returns the number of beams changed.
  int carve(const BeamModel& m, const LaserEvidence& e, const LaserCarveSettings& s, BeamData& d) const;

 private:
  enum : unsigned char { kOpen = 0, kProven = 1, kOutside = 2 };  // kOutside: between two intervals
  struct Span {
    long i_lo = 0;       // the first lattice index
    int count = 0;       // lattice points
    size_t first = 0;    // into state_
  };
  std::vector<Span> spans_;          // per beam (count 0: nothing to carve)
  std::vector<unsigned char> state_;

  // The stages of prove (laser_carve.cpp): which points each frame's culling cells list, then per
  // beam the frames' own proofs and the completed pairs of sheets.
  struct Listings;
  struct BeamAtHand;
  static Listings list_frames(const BeamModel& m, const LaserEvidence& e, const std::vector<int>& added,
                              const std::vector<int>& sheet_pairs);
  static long prove_own_frames(BeamAtHand& beam, const LaserEvidence& e, const LaserCarveSettings& s,
                               const std::vector<int>& added);
  static long prove_sheet_pairs(BeamAtHand& beam, const LaserEvidence& e, const LaserCarveSettings& s,
                                const std::vector<int>& sheet_pairs);
};

// Carves every beam where the laser proves it empty (every frame of e proven at once, then
// LaserProofs::carve); returns the number of beams changed.
int laser_carve(const BeamModel& m, const LaserEvidence& e, const LaserCarveSettings& s, BeamData& d);

}  // namespace beamgrasp
