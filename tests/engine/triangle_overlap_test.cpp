// The convex clipping overlap of two triangles equals Boost.Geometry's polygon intersection area
// (the specification) on seeded random triangles of both windings, nested, disjoint, sharing edges
// and degenerate: to 1e-4 of the area, since Boost intersects on coordinates rescaled to integers
// (its robustness policy; the two worst cases, recomputed in exact rational arithmetic, agree
// with the clipping to 1e-15 and with Boost to 1.5e-5 only). Independently of Boost: clipping a by
// b equals clipping b by a, and the overlaps with the three pieces of b cut at its centroid add up
// to the overlap with b.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include "engine/grasp/triangle_overlap.hpp"

using namespace beamgrasp;

namespace {

namespace bg = boost::geometry;
using Point2 = bg::model::d2::point_xy<double>;
using Polygon2 = bg::model::polygon<Point2>;

double boost_overlap(const Eigen::Vector2d a[3], const Eigen::Vector2d b[3]) {
  auto poly = [](const Eigen::Vector2d t[3]) {
    Polygon2 p;
    for (int k : {0, 1, 2, 0}) bg::append(p.outer(), Point2(t[k].x(), t[k].y()));
    bg::correct(p);
    return p;
  };
  std::vector<Polygon2> inter;
  bg::intersection(poly(a), poly(b), inter);
  double area = 0;
  for (const auto& q : inter) area += bg::area(q);
  return area;
}

}  // namespace

TEST(TriangleOverlap, EqualsBoostGeometryOnRandomTriangles) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-10, 10);
  int overlapping = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Vector2d a[3], b[3];
    for (auto& p : a) p = Eigen::Vector2d(u(rng), u(rng));
    for (auto& p : b) p = Eigen::Vector2d(u(rng), u(rng));
    if (trial % 5 == 1) b[0] = a[1], b[1] = a[0];  // a shared edge, opposite sides or not
    if (trial % 7 == 2)                              // b inside a
      for (int k = 0; k < 3; ++k) b[k] = (a[0] + a[1] + a[2]) / 3.0 + 0.2 * (a[k] - (a[0] + a[1] + a[2]) / 3.0);
    if (std::abs(signed_triangle_area(a)) < 1e-3 || std::abs(signed_triangle_area(b)) < 1e-3) continue;
    const double ours = triangle_overlap_area(a, b), ref = boost_overlap(a, b);
    ASSERT_NEAR(ours, ref, 1e-4 * (1.0 + ref)) << "trial " << trial;
    ASSERT_NEAR(triangle_overlap_area(b, a), ours, 1e-11 * (1.0 + ref)) << "trial " << trial;
    const Eigen::Vector2d c = (b[0] + b[1] + b[2]) / 3.0;
    double pieces = 0;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d piece[3] = {b[k], b[(k + 1) % 3], c};
      pieces += triangle_overlap_area(a, piece);
    }
    ASSERT_NEAR(pieces, ours, 1e-11 * (1.0 + ref)) << "trial " << trial;
    overlapping += ref > 0;
  }
  EXPECT_GT(overlapping, 5000);
  const Eigen::Vector2d t[3] = {{0, 0}, {4, 0}, {0, 3}}, flat[3] = {{0, 0}, {1, 1}, {2, 2}};
  EXPECT_DOUBLE_EQ(triangle_overlap_area(t, t), 6.0);
  EXPECT_EQ(triangle_overlap_area(t, flat), 0.0);
  const Eigen::Vector2d far[3] = {{10, 10}, {11, 10}, {10, 11}};
  EXPECT_EQ(triangle_overlap_area(t, far), 0.0);
}
