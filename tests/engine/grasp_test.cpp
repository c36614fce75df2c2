// Grasp planning (III): known solids give the expected pairs; the checks can fail; the bundled
// captures' grasps hold on the true objects; grasp.json follows the spec.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>

#include <nlohmann/json.hpp>

#include "engine/grasp/grasp.hpp"
#include "eval/grasp_eval.hpp"
#include "engine/grasp/pad_grasps.hpp"
#include "engine/scene/scene_objects.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/core/raycast.hpp"
#include "io/capture_io.hpp"
#include "io/grasp_io.hpp"
#include "io/mesh_io.hpp"
#include "kernels/facet_group.hpp"
#include "robot/sim/object_meshes.hpp"

using namespace beamgrasp;

namespace {

// Exact meshes need no smoothing (it is for the beam grid's staircase).
PlanSettings exact_mesh_settings() {
  PlanSettings s;
  s.patches.smoothing_iterations = 0;
  return s;
}

TriangleMesh rotated(const TriangleMesh& m, double deg, const Eigen::Vector3d& axis) {
  const Eigen::Matrix3d r(Eigen::AngleAxisd(deg * std::numbers::pi / 180, axis.normalized()));
  TriangleMesh out = transformed(m, make_pose(r, Eigen::Vector3d::Zero()));
  Eigen::Vector3d lo, hi;
  mesh_bounds(out, lo, hi);
  return transformed(out, make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -lo.z())));
}

}  // namespace

TEST(Grasp, BoxGivesItsLargestOppositeFacesCentred) {
  const PlanResult r = plan_grasp(sim::make_box(50, 30, 20), Gripper{}, exact_mesh_settings());
  ASSERT_FALSE(r.grasps.empty()) << r.reason;
  const Grasp& g = r.grasps.front();
  EXPECT_NEAR(g.width, 30.0, 1e-6);  // the 50 x 20 faces, 30 apart
  EXPECT_NEAR(g.common_area, 1000.0, 1e-6);
  // The closing line through the faces' centroids (the paper's jaw tip), the pads seated past it
  // as far as the fingers keep clear of the table: 9 of the 10 mm asked for.
  for (const Contact& c : g.contacts) EXPECT_NEAR(c.point.z(), 10.0, 1e-6);
  const PlanSettings s = exact_mesh_settings();
  EXPECT_LT((g.world_from_tool.topRightCorner<3, 1>() - Eigen::Vector3d(0, 0, s.table_clearance)).norm(), 1e-6);
  EXPECT_NEAR(std::abs(g.world_from_tool(1, 1)), 1.0, 1e-9);  // closing along world y
  EXPECT_NEAR(g.world_from_tool(2, 2), -1.0, 1e-9);          // approach straight down
  EXPECT_TRUE(g.force_closure);
  EXPECT_DOUBLE_EQ(g.robustness, 1.0);
  // Unseated, the tip is on the closing line, as the paper put it.
  PlanSettings paper = s;
  paper.pad_seat = 0;
  const PlanResult tip_on_line = plan_grasp(sim::make_box(50, 30, 20), Gripper{}, paper);
  ASSERT_FALSE(tip_on_line.grasps.empty()) << tip_on_line.reason;
  EXPECT_LT((tip_on_line.grasps.front().world_from_tool.topRightCorner<3, 1>() - Eigen::Vector3d(0, 0, 10)).norm(), 1e-6);
  EXPECT_NEAR(tip_on_line.grasps.front().width, g.width, 1e-9);
}

// A tall box: the pads go the full seat (half their length) past the closing line, and no further
// than the fingers clear its wider base would allow: on a part standing on a wider tier the seat
// stops short or is not taken, and the grasp is still found.
TEST(Grasp, PadsAreSeatedHalfTheirLengthPastTheClosingLineWhereThePartAllows) {
  const PlanSettings s = exact_mesh_settings();
  const PlanResult tall = plan_grasp(sim::make_box(50, 30, 60), Gripper{}, s);
  ASSERT_FALSE(tall.grasps.empty()) << tall.reason;
  const Grasp& g = tall.grasps.front();
  EXPECT_NEAR(g.contacts[0].point.z(), 30.0, 1e-6);
  EXPECT_NEAR(g.world_from_tool(2, 3), 30.0 - s.pad_seat * Gripper{}.jaw_length, 1e-6);
  // A 30 mm wide block standing 12 mm up on a 56 mm wide base: seated 10 mm, the pads' lower half
  // would meet the base first; the grasp is taken with a shallower seat.
  TriangleMesh tiers = sim::make_box(56, 56, 10);
  TriangleMesh top = transformed(sim::make_box(50, 30, 20), make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 9.9)));
  const int base = int(tiers.vertices.size());
  tiers.vertices.insert(tiers.vertices.end(), top.vertices.begin(), top.vertices.end());
  for (const Eigen::Vector3i& t : top.triangles) tiers.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  const PlanResult stepped = plan_grasp(tiers, Gripper{}, s);
  ASSERT_FALSE(stepped.grasps.empty()) << stepped.reason;
  const Grasp& h = stepped.grasps.front();
  EXPECT_NEAR(h.width, 30.0, 1e-6);
  EXPECT_GE(h.world_from_tool(2, 3), 9.9);                       // the pads end above the base
  EXPECT_LT(h.world_from_tool(2, 3), h.contacts[0].point.z() - 1.0);  // and still past the line
  std::printf("stepped: closing line at %.2f mm, tip at %.2f mm\n", h.contacts[0].point.z(), h.world_from_tool(2, 3));
}

TEST(Grasp, HexagonalPrismGivesTwoOppositeFlats) {
  const PlanResult r = plan_grasp(sim::make_hex_prism(30, 16), Gripper{}, exact_mesh_settings());
  ASSERT_FALSE(r.grasps.empty()) << r.reason;
  const Grasp& g = r.grasps.front();
  EXPECT_NEAR(g.width, 30.0, 1e-6);
  EXPECT_NEAR(g.contacts[0].patch_normal.dot(g.contacts[1].patch_normal), -1.0, 1e-9);
  EXPECT_NEAR(g.contacts[0].patch_normal.z(), 0.0, 1e-9);
}

TEST(Grasp, TiltedBoxGivesJawsParallelToItsTiltedFaces) {
  const TriangleMesh box = rotated(sim::make_box(50, 30, 20), 20.0, Eigen::Vector3d::UnitX());
  const PlanResult r = plan_grasp(box, Gripper{}, exact_mesh_settings());
  ASSERT_FALSE(r.grasps.empty()) << r.reason;
  const Grasp& g = r.grasps.front();
  const Eigen::Vector3d y = g.world_from_tool.block<3, 1>(0, 1);
  const Eigen::Vector3d face = Eigen::AngleAxisd(20 * std::numbers::pi / 180, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitY();
  EXPECT_GT(std::abs(y.dot(face)), std::cos(0.5 * std::numbers::pi / 180));
  EXPECT_NEAR(g.width, 30.0, 1e-6);
}

TEST(Grasp, WiderThanTheOpeningEverywhereIsNotFound) {
  const PlanResult r = plan_grasp(sim::make_box(80, 70, 20), Gripper{}, exact_mesh_settings());
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_NE(r.reason.find("wider than the gripper opening"), std::string::npos) << r.reason;
  EXPECT_GT(r.rejected.at(RejectReason::WiderThanOpening), 0);
  int listed = 0;
  for (const auto& x : r.rejections) listed += x.reason == RejectReason::WiderThanOpening;
  EXPECT_EQ(listed, r.rejected.at(RejectReason::WiderThanOpening));
}

// A width that leaves the open fingers no room beside the part ranks after every other grasp:
// on a slab that fills the open jaws with a block on top, the block is taken first though the
// slab's sides have more common area; the slab alone is still grasped, across its sides, as the
// only choice; without the clearance the slab comes first.
TEST(Grasp, APartThatFillsTheOpenJawsIsGraspedThereOnlyWhenNothingElseIs) {
  const Gripper g;
  PlanSettings s = exact_mesh_settings();
  s.pad_fallback = false;
  const double fill = g.max_opening - 2 * s.open_clearance + 1;  // within the opening, not its clearance
  TriangleMesh slab = sim::make_box(fill, fill, 12);
  const PlanResult alone = plan_grasp(slab, g, s);
  ASSERT_FALSE(alone.grasps.empty()) << alone.reason;
  EXPECT_NEAR(alone.grasps.front().width, fill, 1e-6);
  EXPECT_EQ(alone.tight_grasps, 1);
  EXPECT_TRUE(fills_open_jaws(alone.grasps.front(), g, s));

  TriangleMesh block = sim::make_box(16, 16, 16);
  for (auto& v : block.vertices) v.z() += 12;
  append_mesh(slab, block);
  s.top_k = 3;  // the block's two pairs, then the slab's
  const PlanResult both = plan_grasp(slab, g, s);
  ASSERT_EQ(both.grasps.size(), 3u) << both.reason;
  EXPECT_NEAR(both.grasps[0].width, 16, 1e-6);
  EXPECT_NEAR(both.grasps[1].width, 16, 1e-6);
  EXPECT_NEAR(both.grasps[2].width, fill, 1e-6);
  EXPECT_GT(both.grasps[2].common_area, both.grasps[0].common_area);
  EXPECT_EQ(both.tight_grasps, 1);

  s.open_clearance = 0;
  const PlanResult flush = plan_grasp(slab, g, s);
  ASSERT_EQ(flush.grasps.size(), 3u) << flush.reason;
  EXPECT_NEAR(flush.grasps[0].width, fill, 1e-6);
  EXPECT_EQ(flush.tight_grasps, 0);
}

// The pads' candidates too. On a bar that fills the open jaws end to end and is wider than a pad,
// both ways give the pads the same contact, and the tie goes to the first axis (x, end to end)
// unless the clearance puts that way last.
TEST(PadGrasps, APartThatFillsTheOpenJawsIsClosedOnThereOnlyWhenNothingElseIs) {
  const Gripper g;
  PlanSettings s = exact_mesh_settings();
  s.top_k = 1;
  const double fill = g.max_opening - 2 * s.open_clearance + 1;
  const TriangleMesh slab = sim::make_box(fill, fill, 12);
  std::map<std::string, int> rejected;
  const auto alone = pad_contact_grasps(slab, slab, g, s, PadGraspSettings{}, 1, rejected);
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_TRUE(fills_open_jaws(alone[0], g, s));
  const TriangleMesh bar = sim::make_box(fill, 24, 12);
  const auto across = pad_contact_grasps(bar, bar, g, s, PadGraspSettings{}, 1, rejected);
  ASSERT_EQ(across.size(), 1u);
  EXPECT_NEAR(across[0].width, 24, 0.1);
  s.open_clearance = 0;
  const auto lengthwise = pad_contact_grasps(bar, bar, g, s, PadGraspSettings{}, 1, rejected);
  ASSERT_EQ(lengthwise.size(), 1u);
  EXPECT_NEAR(lengthwise[0].width, fill, 0.1);
}

// A part may be wider than its model by what the views' misregistration carved off (a 60 mm
// hexagonal bar lying on a flat, at three times a real arm's errors, was modelled 55.5 mm long, and
// every one of its five grasps closed end to end on nothing). So a width within 3 mm each side of
// the opening ranks last. Lying on a flat, such a bar has no other anti-parallel pair the jaws reach
// (each slanted side's partner faces the table): the pads close across its corners instead.
TEST(Grasp, ABarModelledAlmostAsLongAsTheOpeningIsClosedOnAcrossFirst) {
  PlanSettings s = exact_mesh_settings();
  s.top_k = 3;
  const TriangleMesh bar = rotated(sim::make_hex_prism(17.3, 55.5), 90, Eigen::Vector3d::UnitX());
  bool flat_down = false;
  const Facets f = facet_geometry(bar);
  for (size_t t = 0; t < f.normal.size(); ++t) flat_down |= f.normal[t].z() < -0.999;
  ASSERT_TRUE(flat_down) << "the bar lies on a flat";
  const PlanResult r = plan_grasp(bar, Gripper{}, s);
  ASSERT_FALSE(r.grasps.empty()) << r.reason;
  EXPECT_LT(r.grasps.front().width, 25.0) << "closed across, not end to end";
  int end_to_end = 0;
  for (const Grasp& g : r.grasps)
    if (g.width > 50) {
      ++end_to_end;
      EXPECT_TRUE(fills_open_jaws(g, Gripper{}, s));
    }
  EXPECT_EQ(r.tight_grasps, end_to_end);
}

// A T of two solids on the table: a fin 60 x 10 x 50 mm, and a 65 x 45 x 40 mm block it stands
// against (too long to close on end to end), which holds 80% of the volume. The fin's faces are the
// largest pair (3000 against 2600 mm^2), its closing line 50 mm from the centre of mass; the
// block's sides are 13 mm from it. By area alone (the paper) the fin comes first; weighed by the
// lever, the block.
TEST(Grasp, PairsNearTheCentreOfMassRankBeforeLargerOnesFarFromIt) {
  TriangleMesh part = transformed(sim::make_box(60, 10, 50), make_pose(Eigen::Matrix3d::Identity(), {30, 0, 0}));
  append_mesh(part, transformed(sim::make_box(65, 45, 40), make_pose(Eigen::Matrix3d::Identity(), {92.5, 0, 0})));
  const double centre_x = (30000 * 30 + 117000 * 92.5) / 147000.0;
  PlanSettings s = exact_mesh_settings();
  s.top_k = 3;
  const PlanResult weighed = plan_grasp(part, Gripper{}, s);
  ASSERT_TRUE(weighed.mass_centre) << "two closed boxes bound a volume";
  EXPECT_NEAR(weighed.mass_centre->x(), centre_x, 1e-6);
  ASSERT_FALSE(weighed.grasps.empty()) << weighed.reason;
  const Grasp& best = weighed.grasps.front();
  EXPECT_NEAR(best.width, 45.0, 0.5) << "across the block";
  EXPECT_NEAR(best.gravity_lever_mm, 92.5 - centre_x, 0.5);
  s.gravity_lever_scale_mm = 0;
  const PlanResult by_area = plan_grasp(part, Gripper{}, s);
  ASSERT_FALSE(by_area.grasps.empty()) << by_area.reason;
  EXPECT_NEAR(by_area.grasps.front().width, 10.0, 0.5) << "across the fin";
  EXPECT_NEAR(by_area.grasps.front().gravity_lever_mm, centre_x - 30, 0.5);
}

// 2 mm of plate: with the tip 1 mm over the table the pads would hold a 1 mm strip of its edge
// (one row of the pads' rays); the patch pairs need 3 mm under the pads.
TEST(Grasp, ThinPlateLyingFlatIsNotGraspedThroughTheTable) {
  const PlanResult r = plan_grasp(sim::make_box(40, 30, 2), Gripper{}, exact_mesh_settings());
  for (const Grasp& g : r.grasps)
    for (const Box& b : finger_boxes(Gripper{}, Gripper{}.max_opening))
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d c = corner(b, k);
        EXPECT_GE(transform_point(g.world_from_tool, c).z(), 0.0);
      }
  EXPECT_TRUE(r.grasps.empty()) << "a 2 mm plate leaves too little under the pads";
  // And the planner says why: how little of its sides the pads reach above the table.
  EXPECT_NE(r.reason.find("the model stands 2.0 mm high, and the pads, kept 1.0 mm above the table, meet at most 1.0 mm"),
            std::string::npos)
      << r.reason;
  EXPECT_NE(r.reason.find("across its thickness one jaw would have to pass under it, below the table"), std::string::npos)
      << r.reason;
}

// A 5 mm plate lying flat: at its edges' centroids (2.5 mm up) the 20 mm pads would hold only
// 2.5 mm of edge; the tip slides down the approach (never closer to the table than the fingers
// allow) until 3 mm of edge lies under them, and the
// plate is grasped across its edges with 3 mm under the pads.
TEST(Grasp, PlateLyingFlatIsGraspedAcrossItsEdgesWithTheTipLowered) {
  const PlanSettings s = exact_mesh_settings();
  const PlanResult r = plan_grasp(sim::make_box(50, 36, 5), Gripper{}, s);
  ASSERT_FALSE(r.grasps.empty()) << r.reason;
  const Grasp& g = r.grasps.front();
  EXPECT_NEAR(g.width, 36.0, 1e-6);  // across the 36 mm, the longer edges' faces
  // The least slide that leaves 3 mm of edge under the pads: the closing line 2 mm up; the pads
  // then seated past it as far as the fingers clear the table.
  for (const Contact& c : g.contacts) EXPECT_NEAR(c.point.z(), 5.0 - s.min_pad_overlap, 1e-6);
  EXPECT_NEAR(g.world_from_tool(2, 3), s.table_clearance, 1e-6);
  for (const Box& b : finger_boxes(Gripper{}, Gripper{}.max_opening))
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d c = corner(b, k);
      EXPECT_GE(transform_point(g.world_from_tool, c).z(), s.table_clearance - 1e-9);
    }
}

// A box (50 x 30 x 20) with a low plate (4 mm) against its +y face: seated half the pads past
// the closing line, the finger on that side comes down onto the plate, opened fully or only to
// the width and the preshape clearance. With the neighbour among the planner's checks the pads
// seat less deep instead (the tip on the closing line, 10 mm up, above the plate and the
// clearance); checked only after planning, as the scene planner once did, every grasp across the
// 30 mm faces is lost.
TEST(Grasp, ANeighbourBesideAFaceRaisesTheTipAboveItInsteadOfLosingTheGrasp) {
  const TriangleMesh box = sim::make_box(50, 30, 20);
  const TriangleMesh plate =
      transformed(sim::make_box(50, 25, 4), make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 15.5 + 12.5, 0)));
  Neighbours plate_beside{surface_samples(plate, 2.0), 3.0};
  PlanSettings s = exact_mesh_settings();
  s.top_k = 5;
  s.pad_fallback = false;
  const auto across_y = [](const Grasp& g) { return std::abs(g.world_from_tool.col(1).y()) > 0.99; };
  const PlanResult blind = plan_grasp(box, Gripper{}, s);
  int blind_across_y = 0;
  double blind_tip = 1e9;
  for (const Grasp& g : blind.grasps)
    if (across_y(g)) {
      ++blind_across_y;
      blind_tip = std::min(blind_tip, g.world_from_tool(2, 3));
      EXPECT_TRUE(neighbour_in_the_way(g, plate_beside, Gripper{}, s)) << "tip at z " << g.world_from_tool(2, 3);
    }
  ASSERT_GE(blind_across_y, 1);
  EXPECT_LT(blind_tip, 4.0) << "alone, the pads seat deep, the tip near the table";
  const PlanResult among = plan_grasp(box, Gripper{}, s, {}, &plate_beside);
  int among_across_y = 0;
  for (const Grasp& g : among.grasps) {
    EXPECT_FALSE(neighbour_in_the_way(g, plate_beside, Gripper{}, s));
    if (!across_y(g)) continue;
    ++among_across_y;
    EXPECT_GE(g.world_from_tool(2, 3), 4.0 + 3.0) << "the tip stays above the plate and the clearance";
    EXPECT_NEAR(g.width, 30.0, 0.1);
  }
  EXPECT_GE(among_across_y, 1);
}

// A bar 12 mm wide and 6 mm high propped as the simulated cycle props parts (18 degrees about an axis 30 degrees from
// x): the side faces' closing axis tilts 15 degrees, so fully open (60 mm) the lower finger would
// reach under the table. The jaws open to the width and the preshape clearance on each side
// instead, and the grasp's waypoints say so; with no room to preshape there is no grasp.
TEST(Grasp, ALowTiltedBarIsApproachedWithTheJawsOpenedOnlySoFar) {
  const TriangleMesh bar = sim::make_box(70, 12, 6);
  const TriangleMesh tilted = transformed(bar, sim::object_pose(bar, sim::PoseKind::Tilted, 1));
  PlanSettings s = exact_mesh_settings();
  const PlanResult r = plan_grasp(tilted, Gripper{}, s);
  ASSERT_FALSE(r.grasps.empty()) << r.reason;
  const Grasp& g = r.grasps.front();
  EXPECT_NEAR(g.width, 12.0, 1e-6);
  EXPECT_NEAR(g.approach_opening, g.width + 2 * s.preshape_clearance, 1e-9);
  const std::vector<Waypoint> w = grasp_waypoints(g, Gripper{}, s);
  EXPECT_EQ(w[0].opening, g.approach_opening);
  EXPECT_EQ(w[1].opening, g.approach_opening);
  // At that gap the fingers clear the table, fully open they would not.
  auto lowest = [&](double opening) {
    double z = 1e30;
    for (const Box& b : finger_boxes(Gripper{}, opening))
      for (int k = 0; k < 8; ++k) z = std::min(z, transform_point(g.world_from_tool, corner(b, k)).z());
    return z;
  };
  EXPECT_GE(lowest(g.approach_opening), s.table_clearance - 1e-9);
  EXPECT_LT(lowest(Gripper{}.max_opening), s.table_clearance);
  EXPECT_TRUE(check_grasp_on_truth(g, Gripper{}, tilted, s.friction).clears_table);
  s.preshape_clearance = 30.0;  // the width and 60 mm: no narrower than fully open
  s.pad_fallback = false;
  const PlanResult open_only = plan_grasp(tilted, Gripper{}, s);
  EXPECT_TRUE(open_only.grasps.empty());
  EXPECT_GT(open_only.rejected.count(RejectReason::FingersHitTable), 0u) << open_only.reason;
}

TEST(Grasp, ConnectivityNeverJoinsSeparateCoplanarFaces) {
  // Two boxes side by side with a gap: their tops are coplanar but separate.
  TriangleMesh two = sim::make_box(20, 20, 10);
  append_mesh(two, transformed(sim::make_box(20, 20, 10), make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(35, 0, 0))));
  const Facets f = facet_geometry(two);
  PatchSettings connected, paper;
  paper.connected = false;
  std::vector<int> lc, lp;
  const int nc = group_facets(two, f, connected, lc), np = group_facets(two, f, paper, lp);
  EXPECT_EQ(nc, 12);  // six faces per box
  EXPECT_EQ(np, 8);   // the paper's grouping joins the coplanar tops, bottoms and +-y faces
  // Every connected-mode patch lies within one box.
  for (int p = 0; p < nc; ++p) {
    int left = 0, right = 0;
    for (size_t t = 0; t < lc.size(); ++t)
      if (lc[t] == p) (f.centroid[t].x() < 17.5 ? left : right)++;
    EXPECT_TRUE(left == 0 || right == 0) << "patch " << p;
  }
}

// The truth check's "within the opening": an object wider than the open jaws is not, whatever the
// width the jaws would report (they start inside it); one that fits is.
TEST(GraspTruth, AnObjectWiderThanTheOpenJawsIsNotWithinTheOpening) {
  Grasp g;
  g.world_from_tool = make_pose(Eigen::Matrix3d(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX())),
                                Eigen::Vector3d(0, 0, 15));  // approach straight down, tip 15 mm up
  // 80 mm across the closing (the open jaws, 60 mm apart, start inside it), with a 10 mm core the
  // jaws' rays meet: they would report a 10 mm width, which the old check took as within.
  TriangleMesh wide = sim::make_box(30, 80, 20);
  append_mesh(wide, sim::make_box(20, 10, 20));
  const GraspTruthCheck w = check_grasp_on_truth(g, Gripper{}, wide, 0.5);
  EXPECT_TRUE(w.both_touch);
  EXPECT_NEAR(w.true_width, 10.0, 1e-6);
  EXPECT_FALSE(w.within_opening) << "the open jaws start inside the object";
  const GraspTruthCheck fits = check_grasp_on_truth(g, Gripper{}, sim::make_box(30, 40, 20), 0.5);
  EXPECT_TRUE(fits.both_touch);
  EXPECT_TRUE(fits.within_opening) << fits.true_width;
  EXPECT_NEAR(fits.true_width, 40.0, 1e-6);
}

TEST(Grasp, ForceClosureCanFail) {
  const Eigen::Vector3d p0(0, -10, 0), p1(0, 10, 0);
  EXPECT_TRUE(two_contact_force_closure(p0, {0, -1, 0}, p1, {0, 1, 0}, 0.5));
  // Normals 40 degrees off the contact line: outside a mu = 0.5 cone (26.6 degrees).
  const Eigen::Vector3d n0 = Eigen::AngleAxisd(40 * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(0, -1, 0);
  EXPECT_FALSE(two_contact_force_closure(p0, n0, p1, {0, 1, 0}, 0.5));
  EXPECT_TRUE(two_contact_force_closure(p0, n0, p1, {0, 1, 0}, 1.0));
}

TEST(FacetGroupRef, PaperGroupingOfABox) {
  const TriangleMesh box = sim::make_box(10, 20, 30);
  const Facets f = facet_geometry(box);
  std::vector<double> nx, ny, nz;
  for (const auto& n : f.normal) {
    nx.push_back(n.x());
    ny.push_back(n.y());
    nz.push_back(n.z());
  }
  std::vector<int> labels(f.normal.size());
  EXPECT_EQ(kernels::group_facets_ref(nx.data(), ny.data(), nz.data(), f.offset.data(), int(labels.size()),
                                      std::cos(0.1), 1.0, labels.data()),
            6);
  for (size_t i = 0; i < labels.size(); i += 2) EXPECT_EQ(labels[i], labels[i + 1]);
}

class BundledGrasp : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledGrasp, PlannedGraspHoldsTheTrueObject) {
  const auto dir = std::filesystem::path(BEAMGRASP_SOURCE_DIR) / "datasets" / GetParam();
  const Capture c = io::read_capture(dir);
  const ModelResult m = build_model(c, {});
  const PlanSettings s;
  const PlanResult r = plan_grasp(m.mesh, Gripper{}, s);
  ASSERT_FALSE(r.grasps.empty()) << r.reason;
  const TriangleMesh truth = transformed(io::read_mesh(dir / c.truth->mesh_file), c.truth->world_from_object);
  const GraspTruthCheck t = check_grasp_on_truth(r.grasps.front(), Gripper{}, truth, s.friction);
  EXPECT_TRUE(t.both_touch);
  EXPECT_TRUE(t.force_closure);
  EXPECT_TRUE(t.within_opening) << t.true_width;
  EXPECT_TRUE(t.clears_table);
  // The chosen pair's patches are each one connected piece of the surface (connectivity mode):
  // every facet of the patch is reached from its first through edges shared within the patch.
  for (const Contact& c : r.grasps.front().contacts) {
    const Contact* contact = &c;
    if (contact->patch < 0) continue;  // a grasp found by closing the pads has no patch
    const Patch& p = r.patches.at(size_t(contact->patch));
    ASSERT_FALSE(p.facets.empty());
    std::map<std::pair<int, int>, std::vector<int>> by_edge;
    for (int f : p.facets)
      for (int k = 0; k < 3; ++k) {
        const int u = r.surface.triangles[f][k], v = r.surface.triangles[f][(k + 1) % 3];
        by_edge[{std::min(u, v), std::max(u, v)}].push_back(f);
      }
    std::set<int> seen{p.facets.front()};
    std::vector<int> todo{p.facets.front()};
    while (!todo.empty()) {
      const int f = todo.back();
      todo.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int u = r.surface.triangles[f][k], v = r.surface.triangles[f][(k + 1) % 3];
        for (int g : by_edge[{std::min(u, v), std::max(u, v)}])
          if (seen.insert(g).second) todo.push_back(g);
      }
    }
    EXPECT_EQ(seen.size(), p.facets.size()) << "patch " << contact->patch << " is in pieces";
  }
}

INSTANTIATE_TEST_SUITE_P(Datasets, BundledGrasp,
                         ::testing::Values("hexnut-flat", "hexnut-tilted", "bracket-flat", "bracket-tilted"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (auto& ch : n) if (ch == '-') ch = '_';
                           return n;
                         });

TEST(GraspFile, FollowsTheSpecFoundAndNotFound) {
  const auto dir = std::filesystem::temp_directory_path() / ("beamgrasp-grasp-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  io::GraspFileInputs in;
  const PlanResult found = plan_grasp(sim::make_box(50, 30, 20), Gripper{}, exact_mesh_settings());
  in.plan = &found;
  in.settings = exact_mesh_settings();
  in.robot_from_world = make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(400, 0, 0));
  in.timings_ms = {{"silhouettes", 1}, {"carve", 2}, {"laser", 3}, {"combine", 4}, {"plan", 5}};
  io::write_grasp_file(dir / "grasp.json", in);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "grasp.json"));
  EXPECT_EQ(j["format"], "grasp/1");
  EXPECT_EQ(j["found"], true);
  EXPECT_EQ(j["gripper"]["max_opening"], 60.0);
  EXPECT_EQ(j["grasp"]["world_from_tool"].size(), 16u);
  EXPECT_EQ(j["grasp"]["contacts"].size(), 2u);
  EXPECT_TRUE(j["grasp"]["quality"]["force_closure"].get<bool>());
  ASSERT_EQ(j["waypoints"].size(), 3u);
  EXPECT_EQ(j["waypoints"][0]["name"], "approach");
  EXPECT_EQ(j["waypoints"][2]["name"], "lift");
  EXPECT_NEAR(j["waypoints"][2]["opening"].get<double>(), 30.0, 1e-6);
  const double tip_z = found.grasps.front().world_from_tool(2, 3);
  EXPECT_NEAR(j["grasp"]["world_from_tool"][11].get<double>(), tip_z, 1e-9);
  EXPECT_NEAR(j["waypoints"][2]["world_from_tool"][11].get<double>(), tip_z + 50.0, 1e-6);
  EXPECT_NEAR(j["waypoints"][0]["world_from_tool"][11].get<double>(), tip_z + 60.0, 1e-6);  // backed off up
  EXPECT_EQ(j["robot_from_world"].size(), 16u);
  for (const char* k : {"silhouettes", "carve", "laser", "combine", "plan"}) EXPECT_TRUE(j["timings_ms"].contains(k));

  const PlanResult none = plan_grasp(sim::make_box(80, 70, 20), Gripper{}, exact_mesh_settings());
  in.plan = &none;
  io::write_grasp_file(dir / "grasp.json", in);
  j = nlohmann::json::parse(std::ifstream(dir / "grasp.json"));
  EXPECT_EQ(j["found"], false);
  EXPECT_FALSE(j["reason"].get<std::string>().empty());
  EXPECT_FALSE(j.contains("grasp"));
  EXPECT_FALSE(j.contains("waypoints"));
  std::filesystem::remove_all(dir);
}

TEST(PlanClosure, PatchNormalsKeepTheTiltedBracketsPlateGraspOnTheContourModel) {
  // The tilted bracket's plate is 3 mm thick, 1.5 beams: on the contour carve's model the facets
  // the closing line meets there are 20-25 degrees off the plate, and closure judged with them
  // rejects the 888 mm^2 pair across it; the planner then closes across the plate's ends, which
  // does not hold the true bracket. Judged with the patches' normals the plate pair passes and
  // holds.
  const auto dir = std::filesystem::path(BEAMGRASP_SOURCE_DIR) / "datasets" / "bracket-tilted";
  const Capture c = io::read_capture(dir);
  ModelSettings ms;
  ms.carve.method = CarveMethod::Contour;
  const ModelResult m = build_model(c, ms);
  const TriangleMesh truth = transformed(io::read_mesh(dir / c.truth->mesh_file), c.truth->world_from_object);
  for (bool patch_normals : {true, false}) {
    PlanSettings s;
    s.closure_on_patch_normals = patch_normals;
    const PlanResult r = plan_grasp(m.mesh, Gripper{}, s);
    ASSERT_FALSE(r.grasps.empty()) << r.reason;
    const Grasp& g = r.grasps.front();
    const bool holds = check_grasp_on_truth(g, Gripper{}, truth, s.friction).pass();
    std::printf("closure on %s normals: width %.1f mm, common area %.0f mm^2, holds on the truth: %s\n",
                patch_normals ? "patch" : "facet", g.width, g.common_area, holds ? "yes" : "no");
    if (patch_normals) {
      EXPECT_LT(g.width, 6.0) << "the grasp across the plate";
      EXPECT_GT(g.common_area, 500.0);
      EXPECT_TRUE(holds);
    } else {
      EXPECT_GT(g.width, 30.0) << "what the facets' normals leave: across the plate's ends";
    }
  }
}
