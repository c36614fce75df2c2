// Casting on a patch binned along one direction gives the hit of casting on every facet: on the
// planned patches of bundled captures, for lines along the pairs' closing axes through random points
// near each patch (hits and misses, points on facet edges and vertices among them).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/grasp/patch_cast.hpp"
#include "io/capture_io.hpp"

using namespace beamgrasp;

TEST(PatchCast, BinnedAlongAnAxisGivesTheHitOfEveryFacet) {
  for (const char* name : {"bracket-tilted", "hexnut-flat"}) {
    const Capture c = io::read_capture(std::string(BEAMGRASP_SOURCE_DIR) + "/datasets/" + name);
    const PlanResult plan = plan_grasp(build_model(c, {}).mesh, Gripper{}, PlanSettings{});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int hits = 0, misses = 0, patches = 0;
    for (const Patch& p : plan.patches) {
      if (p.area < 20.0) continue;
      ++patches;
      // The patch's own normal, and a tilted one: both directions cast.
      for (const Eigen::Vector3d& axis : {p.normal, Eigen::Vector3d(p.normal + Eigen::Vector3d(0.2, -0.1, 0.05)).normalized()}) {
        const PatchAlongAxis binned(plan.surface, p, axis);
        for (int i = 0; i < 300; ++i) {
          Eigen::Vector3d o;
          if (i % 3 == 0) {  // exactly a facet's vertex, or the middle of an edge, moved along the axis
            const auto& t = plan.surface.triangles[size_t(p.facets[size_t(rng() % p.facets.size())])];
            const Eigen::Vector3d &a = plan.surface.vertices[t[0]], &b = plan.surface.vertices[t[1]];
            o = (i % 2 ? a : Eigen::Vector3d(0.5 * (a + b))) + 10.0 * axis;
          } else {
            o = p.centroid + 15.0 * Eigen::Vector3d(u(rng), u(rng), u(rng)) + 10.0 * axis;
          }
          for (const Eigen::Vector3d& d : {Eigen::Vector3d(-axis), axis}) {
            const auto want = cast_on_patch(plan.surface, p, o, d), got = binned.cast(plan.surface, o, d);
            ASSERT_EQ(got.has_value(), want.has_value()) << name << " at " << o.transpose();
            if (!want) {
              ++misses;
              continue;
            }
            ++hits;
            ASSERT_EQ(got->facet, want->facet) << name;
            ASSERT_EQ(got->t, want->t) << name;
          }
        }
      }
    }
    EXPECT_GT(patches, 4) << name;
    EXPECT_GT(hits, 500) << name;
    EXPECT_GT(misses, 500) << name;
  }
}
