// Grasps found by closing the pads on the model: on shapes whose faces the patch pairs miss (a
// gear's teeth, a cylinder's round side) they find the width the jaws would stop at.
#include <gtest/gtest.h>

#include "engine/pad_grasps.hpp"
#include "robot/sim/object_set.hpp"
#include "robot/sim/objects.hpp"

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
