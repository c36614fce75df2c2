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

#include <vector>

#include <Eigen/Core>

#include "engine/beam_volume.hpp"
#include "engine/capture.hpp"
#include "engine/laser.hpp"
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

// What the laser frames prove, prepared once per capture.
struct LaserEvidence {
  struct ColumnPeak {
    float v;                      // px, the peak's row
    float depth;                  // mm from the camera centre to the lit point
    int v_first, v_last;          // px, the lit run: rows that saw the lit surface
  };
  struct Frame {
    kernels::ProjectionCamera camera;
    Eigen::Vector3d centre;                       // camera centre, world
    // Peaks per image column as compressed rows: column x's are peaks[column_first[x] ..
    // column_first[x + 1]) (one flat array: the test of every point reads it).
    std::vector<int> column_first;                // (width + 1)
    std::vector<ColumnPeak> peaks;
    bool has_light = false;
    Eigen::Vector3d light_origin, plane_normal, e1, e2;  // world; e1, e2 span the light plane
    double plane_d = 0;
    std::vector<Eigen::Vector2d> profile;         // (angle rad, range mm) from the origin, sorted
    int next_sheet = -1, previous_sheet = -1;     // the neighbouring frames whose light planes are parallel
  };
  std::vector<Frame> frames;
  // Culling: a grid over world x (cells of `cell_mm`) and z (bands of `cell_mm`) listing the frames
  // whose lines of sight or light paths pass through each cell (with a 1 mm margin). A point is
  // tested against its cell's frames only; the result is the same as testing every frame.
  double cell_mm = 2.0, x0 = 0.0, z0 = -5.0;
  int nx = 0, nz = 0;
  std::vector<std::vector<int>> cell_frames;     // (nz x nx)
  long cell_of(const Eigen::Vector3d& p) const;  // index into cell_frames, -1 off the grid
};

// From the triangulated laser points (surface and table) and the capture's frames and light plane.
LaserEvidence gather_laser_evidence(const Capture& capture, const LaserSurface& laser);

// True when some frame proves the world point p empty (testing the frames p's culling cell lists).
bool laser_proves_empty(const LaserEvidence& e, const LaserCarveSettings& s, const Eigen::Vector3d& p);
// The specification laser_proves_empty must equal: every frame tested.
bool laser_proves_empty_ref(const LaserEvidence& e, const LaserCarveSettings& s, const Eigen::Vector3d& p);

// Carves every beam where the laser proves it empty; returns the number of beams changed.
int laser_carve(const BeamModel& m, const LaserEvidence& e, const LaserCarveSettings& s, BeamData& d);

}  // namespace beamgrasp
