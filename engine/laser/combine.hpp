// II.G Combination of the silhouette model with the laser surface: the cookie cutter.
//
// A height map over the workspace's x-y grid (one cell per beam) holds the highest laser point in
// each cell (table points give 0); every beam is cut where it passes above the height of the cells
// it crosses, plus a margin: the X beams (the Y-Z projection), then the Y beams (the X-Z
// projection). Cells the laser never saw (shadow, occlusion) keep the silhouette result.
// Departure from the paper: the height is the maximum over the cell and its 8 neighbours, so a
// cell straddling a vertical wall is not cut below the wall's top; and cutting splits intervals
// (full mode) instead of shortening a single one from its ends (paper mode).
// Limitation: it assumes the top is a height field; an overhang seen from the side can be cut.
#pragma once

#include "engine/carve/beam_volume.hpp"
#include "engine/laser/laser.hpp"

namespace beamgrasp {

struct CombineSettings {
  double margin = 0.5;         // mm kept above the laser height
  bool dilate = true;          // max over the 3x3 cell neighbourhood
  bool single_interval = false;
};

struct HeightMap {
  int nx = 0, ny = 0;
  std::vector<float> height;   // (ny x nx), mm; NaN where the laser saw nothing
  float at(int i, int j) const { return height[size_t(j) * nx + i]; }
};

HeightMap laser_height_map(const BeamModel& m, const LaserSurface& laser, bool dilate);

// Cuts the beams above the height map; returns the number of beams changed.
int cookie_cut(const BeamModel& m, const HeightMap& h, const CombineSettings& s, BeamData& d);

}  // namespace beamgrasp
