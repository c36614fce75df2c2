// III.B step 8's kernel: the area two triangles of the plane have in common.
//
// Both are convex, so the overlap is one triangle clipped by the other's three edge half-planes
// (Sutherland-Hodgman) and its area the shoelace sum. Boost.Geometry's general polygon
// intersection gives the same areas (the test holds it as the specification) at about 50 times
// the cost, which made it the plan's hottest call.
#pragma once

#include <Eigen/Core>

namespace beamgrasp {

// Either winding; a degenerate triangle (zero area) overlaps nothing.
double triangle_overlap_area(const Eigen::Vector2d a[3], const Eigen::Vector2d b[3]);

// Signed area, positive when counter-clockwise.
double signed_triangle_area(const Eigen::Vector2d t[3]);

}  // namespace beamgrasp
