// Grasps found by closing the pads on the model: on shapes whose faces the patch pairs miss (a
// gear's teeth, a cylinder's round side) they find the width the jaws would stop at.
#include <gtest/gtest.h>

#include <numbers>

#include "engine/grasp/pad_grasps.hpp"
#include "robot/sim/object_set.hpp"
#include "robot/sim/object_meshes.hpp"

namespace beamgrasp {
namespace {

std::vector<Grasp> pads_on(const TriangleMesh& m, int wanted, std::map<std::string, int>& rejected) {
  return pad_contact_grasps(m, m, Gripper{}, PlanSettings{}, PadGraspSettings{}, wanted, rejected);
}

TEST(PadGrasps, ABoxIsClosedOnAcrossItsFacesAtTheWidthTheJawsStopAt) {
  std::map<std::string, int> rejected;
  const auto g = pads_on(sim::make_box(50, 32, 20), 3, rejected);
  ASSERT_EQ(g.size(), 3u);
  // The full pad contact is across the 32 mm (either 50 mm face would also be full: the axis
  // order breaks the tie; every grasp is one of the two box widths).
  for (const Grasp& x : g) {
    EXPECT_TRUE(std::abs(x.width - 32.0) < 1e-4 || std::abs(x.width - 50.0) < 1e-4) << x.width;
    EXPECT_TRUE(x.force_closure);
    EXPECT_GE(x.robustness, 0.5);
    EXPECT_NEAR(x.world_from_tool(2, 3), PlanSettings{}.table_clearance, 1e-9);
  }
}

// A round bar lying along x, longer than the opening (24-gon, 24 mm across, 70 mm long).
TriangleMesh round_bar_lying() {
  TriangleMesh m;
  const int n = 24;
  for (int end = 0; end < 2; ++end)
    for (int i = 0; i < n; ++i) {
      const double a = std::numbers::pi / n + 2 * std::numbers::pi * i / n;
      m.vertices.emplace_back(end == 0 ? -35.0 : 35.0, 12 * std::cos(a), 12 * std::cos(std::numbers::pi / n) + 12 * std::sin(a));
    }
  for (int i = 0; i < n; ++i) {
    const int k = (i + 1) % n;
    m.triangles.emplace_back(i, n + k, n + i);  // outward: the ring runs counter-clockwise about +x
    m.triangles.emplace_back(i, k, n + k);
  }
  for (int i = 1; i + 1 < n; ++i) {
    m.triangles.emplace_back(0, i + 1, i);          // the -x end
    m.triangles.emplace_back(n, n + i, n + i + 1);  // the +x end
  }
  return m;
}

// On a round side, a tip one height step higher closes on the same rays (the step is three rows of
// the pad, and the pads cover the side whole): the same squeeze, not listed again.
TEST(PadGrasps, TheSameSqueezeOneStepHigherIsNotListedAgain) {
  std::map<std::string, int> rejected;
  const auto g = pads_on(round_bar_lying(), 6, rejected);
  ASSERT_GE(g.size(), 3u);
  for (size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(g[i].width, 24.0, 0.5);
    for (size_t j = 0; j < i; ++j) {
      const bool same_axis = std::abs(g[i].world_from_tool.block<3, 1>(0, 1).dot(g[j].world_from_tool.block<3, 1>(0, 1))) > 0.999;
      const bool same_contacts = (g[i].contacts[0].point - g[j].contacts[0].point).norm() < 1.0 &&
                                 (g[i].contacts[1].point - g[j].contacts[1].point).norm() < 1.0;
      EXPECT_FALSE(same_axis && same_contacts) << "grasps " << j << " and " << i;
    }
  }
}

TEST(PadGrasps, AGearIsHeldAcrossItsTeethOrItsRim) {
  std::map<std::string, int> rejected;
  const sim::SimObject gear = sim::sim_object("gear");  // a 36 mm disc, teeth to 44 mm
  const auto g = pads_on(gear.mesh, 5, rejected);
  ASSERT_FALSE(g.empty());
  for (const Grasp& x : g) {
    EXPECT_GE(x.width, 35.5);
    EXPECT_LE(x.width, 44.0 + 1e-6);
    EXPECT_TRUE(two_contact_force_closure(x.contacts[0].point, x.contacts[0].normal, x.contacts[1].point,
                                          x.contacts[1].normal, 0.5));
  }
}

TEST(PadGrasps, AnObjectWiderThanTheOpeningEverywhereGivesNothing) {
  std::map<std::string, int> rejected;
  EXPECT_TRUE(pads_on(sim::make_box(80, 70, 20), 3, rejected).empty());
  EXPECT_GT(rejected["pads: wider than the opening"] + rejected["pads: a jaw meets nothing"], 0);
}

TEST(PadGrasps, PlanFillsUpWithPadGraspsOnlyWhenThePairsGiveTooFew) {
  PlanSettings s;
  s.patches.smoothing_iterations = 0;  // an exact box: nothing to smooth
  s.top_k = 1;
  const PlanResult box = plan_grasp(sim::make_box(40, 30, 20), Gripper{}, s);
  EXPECT_EQ(box.pad_grasps, 0);  // the paper's pair was found
  ASSERT_EQ(box.grasps.size(), 1u);
  EXPECT_GE(box.grasps[0].contacts[0].patch, 0);
  // No patch pair at all (every patch under the area threshold): the pads alone find it.
  s.min_patch_area = 1e9;
  const PlanResult pads = plan_grasp(sim::make_box(40, 30, 20), Gripper{}, s);
  ASSERT_EQ(pads.grasps.size(), 1u) << pads.reason;
  EXPECT_EQ(pads.pad_grasps, 1);
  s.min_patch_area = PlanSettings{}.min_patch_area;
  s.top_k = 30;  // more than the box has pairs
  const PlanResult many = plan_grasp(sim::make_box(40, 30, 20), Gripper{}, s);
  EXPECT_GT(many.pad_grasps, 0);
  EXPECT_EQ(many.grasps.back().contacts[0].patch, -1);
}

}  // namespace
}  // namespace beamgrasp
