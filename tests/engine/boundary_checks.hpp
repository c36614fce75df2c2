// Checks shared by the boundary tests (pixel_boundary, subpixel_boundary).
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "engine/silhouette/silhouette_boundary.hpp"

namespace beamgrasp::testing_checks {

// BoundarySegments' contract: every end point is met by an even number of segments, with identical
// coordinates (so the segments close into curves); and no segment is longer than max_length px.
inline void expect_closed_curves(const BoundarySegments& s, double max_length, const std::string& what) {
  std::map<std::pair<double, double>, int> degree;
  for (size_t k = 0; k < s.size(); ++k) {
    ++degree[{s.x0[k], s.y0[k]}];
    ++degree[{s.x1[k], s.y1[k]}];
    EXPECT_LE(std::hypot(s.x1[k] - s.x0[k], s.y1[k] - s.y0[k]), max_length) << what;
  }
  for (const auto& [p, n] : degree) EXPECT_EQ(n % 2, 0) << what << " at " << p.first << "," << p.second;
}

}  // namespace beamgrasp::testing_checks
