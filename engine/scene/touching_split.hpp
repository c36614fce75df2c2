// Two objects that touch are one piece of the scene's model: separate_objects
// (engine/scene/scene_objects.hpp) joins what lies within a few millimetres. This splits such a
// piece where the evidence says it is two, by the first of two rules that holds:
//
// 1. A step along a neck. The model's top, which the laser surface cut (the combined model),
//    rises or falls by min_step_mm or more along the contact (the median over it), and the
//    contact is a neck of the footprint: its length is at most max_neck_ratio of the wider part's
//    extent along it (the contact's cell edges projected on its direction, so that a contact
//    across the grid, a staircase, counts its length and not its edges'). A step alone does not
//    split: an L-bracket lying on its plate steps from 3 to 40 mm along a contact as long as the
//    plate is wide (ratio 1). This neck is loose (0.8) because the step is evidence too.
// 2. A narrow neck alone (engine/scene/footprint_neck.hpp): two parts of one height, each broad,
//    joined where the footprint narrows to a fraction of both (a gear's tooth against a ring).
//    A gear's or a star's footprint has necks everywhere, but to teeth, which are no broad part.
// Two boxes pressed flush along a whole side at one height, or one part laid flush against a wider
// one of another height along the whole side, stay one object: what the silhouettes and the laser
// give cannot tell them from one stepped object.
//
// The footprint and the heights are a map over the beams' cells (the object's mesh cast from
// above at each cell's centre). For rule 1, the top's levels are the heights most cells stand at,
// at least min_step_mm apart; each cell goes to its nearest level and connected cells of one level
// are a region (growing regions by small rises instead let a ramp of the hull's excess between two
// tops join them). Regions under min_part_area_mm2 are merged into the neighbour they share most
// contact with, every pair of regions whose contact fails either test is joined, and regions that
// touch no other (pieces separate_objects joined across a gap) go with the nearest. Each group
// left, by either rule, is an object: the model's beams over its cells, meshed on their own.
#pragma once

#include <optional>
#include <vector>

#include "engine/carve/beam_volume.hpp"
#include "engine/core/mesh.hpp"
#include "engine/scene/footprint_neck.hpp"

namespace beamgrasp {

struct TouchSplitSettings {
  bool enabled = true;
  double min_step_mm = 6.0;
  double max_neck_ratio = 0.8;
  double min_part_area_mm2 = 150.0;
  NeckSettings neck;  // rule 2
};

struct TouchSplit {
  enum class Rule { HeightStep, Neck } rule = Rule::HeightStep;
  std::vector<TriangleMesh> parts;  // closed, world mm: two or more
  // Rule 1:
  double step_mm = 0;               // the smallest median step over the contacts split along
  double contact_mm = 0;            // the longest of those contacts
  double neck_ratio = 0;            // the largest of their ratios
  // Rule 2:
  double neck_mm = 0;               // the widest neck cut
  double part_width_mm = 0;         // the narrowest part beside a cut, its inscribed diameter
};

// `object` (a piece of the model `solid`, carved in `beams`) split where it touches another, or
// nothing when no contact qualifies.
std::optional<TouchSplit> split_touching(const TriangleMesh& object, const BeamModel& beams, const BeamData& solid,
                                         const TouchSplitSettings& s = {});

}  // namespace beamgrasp
