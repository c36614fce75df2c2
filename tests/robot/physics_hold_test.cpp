// The physics judge of a pick (MuJoCo): a known-good grasp holds, known-bad ones drop; the convex
// parts of every object add up to its solid.
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/core/mesh.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/household_set.hpp"
#include "robot/sim/physics_hold.hpp"

namespace beamgrasp {
namespace {

// Jaws pointing down (tool z = -world z), closing along world `closing` (horizontal), tip at `tip`.
Pose jaws_down(const Eigen::Vector3d& tip, const Eigen::Vector3d& closing) {
  Eigen::Matrix3d r;
  r.col(1) = closing.normalized();
  r.col(2) = -Eigen::Vector3d::UnitZ();
  r.col(0) = r.col(1).cross(r.col(2));
  return make_pose(r, tip);
}

TEST(PhysicsHold, ABoxGraspedAcrossItsFacesIsLiftedAndHeld) {
  const sim::SimObject box = sim::sim_object("box");  // 50 x 32 x 20
  const Pose flat = sim::object_pose(box.mesh, sim::PoseKind::Flat, 1);
  const sim::PhysicsHold h = sim::judge_hold_with_physics(box, flat, jaws_down({0, 0, 15}, {0, 1, 0}), Gripper{},
                                                          sim::PhysicsHoldSettings{});
  EXPECT_TRUE(h.held) << h.detail;
  EXPECT_NEAR(h.width_mm, 32.0, 0.5) << h.detail;
  EXPECT_GT(h.rise_mm, 95.0);
}

TEST(PhysicsHold, TheHexNutGraspedAcrossItsFlatsIsHeld) {
  const sim::SimObject nut = sim::sim_object("hexnut");
  const Pose flat = sim::object_pose(nut.mesh, sim::PoseKind::Flat, 1);
  // Across two flats (30 mm): the flats' normals are at 30 + 60k degrees (a corner on +x).
  const Eigen::Vector3d across(std::cos(std::numbers::pi / 6), std::sin(std::numbers::pi / 6), 0);
  const sim::PhysicsHold h =
      sim::judge_hold_with_physics(nut, flat, jaws_down({0, 0, 12}, across), Gripper{}, sim::PhysicsHoldSettings{});
  EXPECT_TRUE(h.held) << h.detail;
  EXPECT_NEAR(h.width_mm, 30.0, 0.5) << h.detail;
}

TEST(PhysicsHold, JawsBesideTheObjectCloseOnNothing) {
  const sim::SimObject box = sim::sim_object("box");
  const Pose flat = sim::object_pose(box.mesh, sim::PoseKind::Flat, 1);
  const sim::PhysicsHold h = sim::judge_hold_with_physics(box, flat, jaws_down({100, 0, 15}, {1, 0, 0}), Gripper{},
                                                          sim::PhysicsHoldSettings{});
  EXPECT_FALSE(h.held);
  EXPECT_FALSE(h.touched) << h.detail;
}

TEST(PhysicsHold, AWedgeSqueezedOnItsSlopeOnASlipperySurfaceIsDropped) {
  // The wedge's vertical back face against its 40-degree slope: the slope's normal is far outside
  // a friction cone of 0.2, so the squeeze pushes the wedge out of the jaws.
  const sim::SimObject wedge = sim::sim_object("wedge");
  const Pose flat = sim::object_pose(wedge.mesh, sim::PoseKind::Flat, 1);
  sim::PhysicsHoldSettings slippery;
  slippery.friction = 0.2;
  const sim::PhysicsHold h =
      sim::judge_hold_with_physics(wedge, flat, jaws_down({0, 0, 14}, {1, 0, 0}), Gripper{}, slippery);
  EXPECT_FALSE(h.held) << h.detail;
  EXPECT_TRUE(h.touched) << h.detail;
  // The same grasp across its 45 mm length (two parallel end faces) holds.
  const sim::PhysicsHold ok =
      sim::judge_hold_with_physics(wedge, flat, jaws_down({-8, 0, 10}, {0, 1, 0}), Gripper{}, slippery);
  EXPECT_TRUE(ok.held) << ok.detail;
}

// Why the planner seats the pads past the closing line (PlanSettings::pad_seat): flat pads meet a
// ball where its normal lies along the closing axis, at its equator. With the jaw tips 3 mm above
// it (the paper's tip on a closing line above the equator) the tip edges squeeze the ball, and it
// is pressed out of the jaws; with the tips 7 mm below it the pads' faces hold it.
TEST(PhysicsHold, ABallSqueezedOnThePadsTipEdgesIsDroppedAndOnTheirFacesHeld) {
  sim::SimObject ball;
  ball.name = "ball";
  ball.mesh = sim::make_sphere(15.0, Eigen::Vector3d(0, 0, 15.0), 3);
  ball.parts = {ball.mesh.vertices};  // convex: one part
  const Pose flat = sim::object_pose(ball.mesh, sim::PoseKind::Flat, 1);
  const double equator = flat(2, 3) + 15.0;
  const sim::PhysicsHold edges = sim::judge_hold_with_physics(ball, flat, jaws_down({0, 0, equator + 3.0}, {0, 1, 0}),
                                                              Gripper{}, sim::PhysicsHoldSettings{});
  EXPECT_FALSE(edges.held) << edges.detail;
  EXPECT_TRUE(edges.touched) << edges.detail;
  const sim::PhysicsHold faces = sim::judge_hold_with_physics(ball, flat, jaws_down({0, 0, equator - 7.0}, {0, 1, 0}),
                                                              Gripper{}, sim::PhysicsHoldSettings{});
  EXPECT_TRUE(faces.held) << faces.detail;
}

TEST(PhysicsHold, ABoxGraspedAcrossACornerIsDropped) {
  // Jaws closing along the box's diagonal at one corner: each pad meets an edge at 45 degrees and
  // the box turns out of the jaws (or never sits between them).
  const sim::SimObject box = sim::sim_object("box");
  const Pose flat = sim::object_pose(box.mesh, sim::PoseKind::Flat, 1);
  const sim::PhysicsHold h = sim::judge_hold_with_physics(box, flat, jaws_down({25, 16, 15}, {1, -1, 0}), Gripper{},
                                                          sim::PhysicsHoldSettings{});
  EXPECT_FALSE(h.held) << h.detail;
  EXPECT_TRUE(h.touched) << h.detail;
}

// A scene of many convex parts (the ring's 64, the gear's 13 and the bracket's, 341 in all, as
// scene seed 8 of three objects lays them out): with room for 500 contacts MuJoCo dropped the
// jaws' contacts, the jaws "closed on nothing" and every pick of that scene was judged a slip.
TEST(PhysicsHold, ARingBesideAGearAndABracketIsHeldWhereTheirContactsFillTheOldBuffer) {
  const sim::SimObject gear = sim::sim_object("gear"), bracket = sim::sim_object("bracket"), ring = sim::sim_object("ring");
  ASSERT_GT(gear.parts.size() + bracket.parts.size() + ring.parts.size(), 200u);
  const auto yawed = [](double deg, const Eigen::Vector3d& at) {
    return make_pose(Eigen::AngleAxisd(deg * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix(), at);
  };
  // The gear's tooth touches the ring (44 mm between centres: 22 + 22); the bracket stands on its
  // side 20 mm beyond the ring.
  const Eigen::Matrix3d on_side = (Eigen::Matrix3d() << 0.8151, 0, 0.5793, 0.5793, 0, -0.8151, 0, 1, 0).finished();
  const std::vector<sim::PhysicsBody> bodies{{&gear, yawed(168, {-18.82, 9.09, 0})},
                                             {&bracket, make_pose(on_side, {52.09, 27.34, 15.0})},
                                             {&ring, yawed(-46.6, {11.30, 41.20, 0})}};
  // Across the ring's outer diameter, closing square to the line towards the gear.
  const Eigen::Vector3d towards_gear = Eigen::Vector3d(-18.82 - 11.30, 9.09 - 41.20, 0).normalized();
  const Eigen::Vector3d closing(towards_gear.y(), -towards_gear.x(), 0);
  const sim::SceneHold h = sim::judge_scene_hold_with_physics(bodies, jaws_down({11.30, 41.20, 3}, closing), Gripper{},
                                                              sim::PhysicsHoldSettings{});
  EXPECT_EQ(h.held, 2) << h.hold.detail;
  EXPECT_NEAR(h.hold.width_mm, 44.0, 0.7) << h.hold.detail;
  ASSERT_EQ(h.end_poses.size(), 3u);
  // The neighbours stay where they were.
  EXPECT_LT((h.end_poses[0].topRightCorner<3, 1>() - bodies[0].world_from_object.topRightCorner<3, 1>()).norm(), 2.0);
  EXPECT_LT((h.end_poses[1].topRightCorner<3, 1>() - bodies[1].world_from_object.topRightCorner<3, 1>()).norm(), 2.0);
}

// The parts of each object, as the physics engine builds their hulls, add up to the mesh's volume
// (they may overlap by the 0.1-0.5 mm that joins the procedural parts).
TEST(PhysicsHold, ConvexPartsAddUpToEachSolid) {
  std::vector<std::string> names = sim::object_set_names();
  names.insert(names.begin(), {"hexnut", "bracket"});
  for (const auto& n : sim::household_set_names()) names.push_back(n);
  for (const auto& name : names) {
    const sim::SimObject o = sim::sim_object(name);
    double parts = 0;
    for (const auto& p : o.parts) parts += sim::physics_part_volume(p);
    const double solid = mesh_volume(o.mesh);
    EXPECT_GT(parts, 0.97 * solid) << name;
    EXPECT_LT(parts, 1.03 * solid) << name;
    std::printf("%-10s %3zu parts, %8.0f mm^3 (mesh %8.0f)\n", name.c_str(), o.parts.size(), parts, solid);
  }
  // A mesh read from a file is decomposed into voxel boxes within half a voxel of its solid.
  const auto boxes = sim::decompose_convex(sim::make_hex_nut(), 1.0);
  double v = 0;
  for (const auto& p : boxes) v += sim::physics_part_volume(p);
  EXPECT_NEAR(v, mesh_volume(sim::make_hex_nut()), 0.06 * mesh_volume(sim::make_hex_nut()));
  EXPECT_GT(boxes.size(), 4u);
}

}  // namespace
}  // namespace beamgrasp
