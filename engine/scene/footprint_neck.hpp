// Two objects of one height that touch leave no step in the top for touching_split to find, but
// their footprint (the piece seen from above) is two broad shapes joined by a neck: a gear's tooth
// against a ring, two cans side by side. This finds such a neck.
//
// The footprint's holes are filled first (a ring's hole is not a neck), then each cell's distance
// to the footprint's edge is taken (its inscribed radius there). A part is a hill of that distance;
// two parts meet at a saddle. The footprint is cut where a saddle is low against both hills it
// joins: at most max_saddle_ratio of the lower peak, each peak at least min_peak_mm (the part at
// least twice that wide) and each part at least min_part_area_mm2. The cells then go to the hills
// by flooding from the peaks down (a watershed of the distance), so the cut runs along the neck.
//
// What it does not split, by design: a gear's teeth, a spoon's handle or a mug's (their own
// inscribed radius is small, so they are no hill), an L or a plate (no neck), and two boxes
// pressed flush along a whole side (their footprint is one rectangle: nothing seen from above or
// by the laser tells them from one box).
#pragma once

#include <optional>
#include <vector>

namespace beamgrasp {

struct NeckSettings {
  bool enabled = true;
  double max_saddle_ratio = 0.4;
  double min_peak_mm = 6.0;
  double min_part_area_mm2 = 400.0;
};

struct NeckCut {
  std::vector<int> part_of_cell;  // per cell: 0 .. parts - 1, -1 off the footprint
  int parts = 0;
  double saddle_mm = 0;       // the highest saddle cut: the neck's half width
  double lower_peak_mm = 0;   // the lowest peak beside a cut: the narrower part's inscribed radius
};

// `footprint`: w x h cells of cell_mm, row-major, non-zero on the piece. Nothing when no neck
// qualifies. Cells of the footprint not reached from any peak (a piece apart from the rest) go to
// the nearest part.
std::optional<NeckCut> cut_at_necks(const std::vector<unsigned char>& footprint, int w, int h, double cell_mm,
                                    const NeckSettings& s = {});

}  // namespace beamgrasp
