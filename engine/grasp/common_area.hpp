// III.B step 8: the common projected area of two patches seen along the closing axis (the paper's
// DGSP), the area the pads can grip on both at once.
//
// The facets of a nearly flat patch do not overlap in projection, so the overlap of the two
// patches is the sum of their facets' pairwise overlaps (exact, by convex clipping:
// engine/grasp/triangle_overlap.hpp) over the pairs whose bounding boxes meet.
#pragma once

#include <Eigen/Core>

#include "engine/core/mesh.hpp"
#include "engine/grasp/patches.hpp"

namespace beamgrasp {

// The specification: b's triangles swept in order of their boxes' least u (the plane spanned by
// u = axis.unitOrthogonal() and w = axis x u); each of a's triangles takes, in that order, those
// that start no more than b's widest triangle left of it and no further right than its box, and
// whose boxes meet its own. A face's patch lies across the whole strip, so each triangle visits a
// strip of b (O(n^1.5) for n facets: at 0.5 mm beams it was half of the plan).
double common_projected_area_ref(const TriangleMesh& mesh, const Patch& a, const Patch& b, const Eigen::Vector3d& axis);

// The same pairs found through a grid over b's boxes, each a triangle visiting the cells its box
// covers, their overlaps on every core, then added in the sweep's order: the reference's area bit
// for bit.
double common_projected_area(const TriangleMesh& mesh, const Patch& a, const Patch& b, const Eigen::Vector3d& axis);

}  // namespace beamgrasp
