// What the laser frames saw, gathered for the laser carve (engine/laser/laser_carve.hpp): per
// frame its lit pixels' peaks and depths, its light plane and lit profile, its neighbouring sheets,
// and a culling grid listing the frames whose lines of sight or light paths pass each cell.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/core/capture.hpp"
#include "engine/laser/laser.hpp"
#include "kernels/camera_project.hpp"

namespace beamgrasp {

// What the laser frames prove: each frame prepared when it arrives, the culling grid fixed by the
// workspace (so that no frame still to come changes it).
struct LaserEvidence {
  struct ColumnPeak {
    float v;                      // px, the peak's row
    float depth;                  // mm from the camera centre to the lit point
    int v_first, v_last;          // px, the lit run: rows that saw the lit surface
  };
  struct Frame {
    bool prepared = false;                        // its points are in (prepare_laser_frame)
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
    // Per band of the culling grid, the x range (min, max; empty when min > max) that this frame's
    // lines of sight and light paths span.
    std::vector<Eigen::Vector2d> band_x;          // (nz)
  };
  std::vector<Frame> frames;
  // Culling: a grid over world x (cells of `cell_mm`) and z (bands of `cell_mm`) listing the frames
  // whose lines of sight or light paths pass through each cell (with a 1 mm margin). A point is
  // tested against its cell's frames only; the result is the same as testing every frame. The
  // grid covers the workspace (2 mm wider in x, from z0 up to 2 mm over its top): points outside
  // it are never proven empty.
  double cell_mm = 2.0, x0 = 0.0, z0 = -5.0;
  int nx = 0, nz = 0;
  std::vector<std::vector<int>> cell_frames;     // (nz x nx), filled by index_laser_cells
  long cell_of(const Eigen::Vector3d& p) const;  // index into cell_frames, -1 off the grid
  int band_of(double z) const;                   // iz of the band holding z, -1 off the grid
  int column_of(double x) const;                 // ix of the cell column holding x, -1 off the grid
  // The cells of band iz that frame f lists, ix in [first, second] (empty when first > second).
  std::pair<int, int> cells_listing(const Frame& f, int iz) const;
};

// The evidence of no frame yet: `frames` sized to the capture's laser frames, the grid laid over
// its workspace.
LaserEvidence empty_laser_evidence(const Capture& capture);
// Prepares frame `index` from its triangulated points (`points.surface` then `points.table`, each
// in its order; every point's `frame` is `index`). Writes e.frames[index] only, so frames may be
// prepared on several threads.
void prepare_laser_frame(const Capture& capture, size_t index, const LaserSurface& points, LaserEvidence& e);
// Links frame `index` with its prepared neighbours when their light planes make a sweep (parallel
// to 0.5 degree, both lit): the between-sheets proof's pairs. Serial (it writes the neighbours).
void link_laser_sheets(LaserEvidence& e, size_t index);
// Fills e.cell_frames from the prepared frames' band ranges (each list in ascending frame order).
void index_laser_cells(LaserEvidence& e);

// From the triangulated laser points (surface and table) and the capture's frames and light plane:
// every frame prepared, linked and indexed.
LaserEvidence gather_laser_evidence(const Capture& capture, const LaserSurface& laser);

}  // namespace beamgrasp
