// Motions that can be trusted: reachability before any motion, dense straight-line checks, table
// clearance, the IK branch nearest the current joints, the jaws' symmetry, and motion timing.
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "robot/motion.hpp"
#include "robot/serial/robot_error.hpp"
#include "robot/serial/pose6.hpp"
#include "robot/sim/workcell.hpp"

namespace beamgrasp {
namespace {

struct Arm {
  robot::ArmKinematics arm{robot::default_arm_urdf(), "base", "flange"};
  sim::RigAsBuilt built = sim::rig_as_built(arm, true, 0);
  robot::MotionLimits limits;
  robot::MotionPlanner planner{arm, built.robot_from_world,
                               robot::default_flange_body(built.flange_from_camera, built.flange_from_laser,
                                                          built.flange_from_tool, 60.0, limits),
                               limits};
  robot::Joints home = sim::home_joints(arm, built.robot_from_world);
  // The flange pose putting the tool straight down at world point p, jaws closing along yaw.
  Pose tool_down(const Eigen::Vector3d& p, double yaw_deg) const {
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw_deg * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    return built.robot_from_world * make_pose(r, p) * rigid_inverse(built.flange_from_tool);
  }
};

const Arm& arm() {
  static const Arm a;
  return a;
}

TEST(Motion, TrapezoidTimesAndDistances) {
  EXPECT_DOUBLE_EQ(robot::trapezoid_time(0, 1, 1), 0);
  EXPECT_NEAR(robot::trapezoid_time(1.0, 10.0, 1.0), 2.0, 1e-12);  // a triangle: 2 sqrt(d / a)
  EXPECT_NEAR(robot::trapezoid_time(100.0, 10.0, 10.0), 11.0, 1e-12);
  EXPECT_NEAR(robot::trapezoid_distance(11.0, 100.0, 10.0, 10.0), 100.0, 1e-9);
  EXPECT_NEAR(robot::trapezoid_distance(5.5, 100.0, 10.0, 10.0), 50.0, 1e-9);  // symmetric
}

TEST(Motion, JointMoveIsTimedByItsSlowestJointAndChecked) {
  const Arm& a = arm();
  const Pose target = a.tool_down({0, 0, 80}, 0);
  const robot::PlannedMotion m = a.planner.plan(a.home, target, robot::MotionKind::Joint, "test");
  ASSERT_GE(m.path.size(), 2u);
  EXPECT_GT(m.duration, 0.3);
  EXPECT_LT(m.duration, 10.0);
  // It ends where asked.
  const Pose reached = a.arm.forward(m.path.back());
  EXPECT_LT((reached.topRightCorner<3, 1>() - target.topRightCorner<3, 1>()).norm(), 0.05);
  // And the schedule runs 0 -> 1 monotonically.
  double last = -1;
  for (double t = 0; t <= m.duration; t += m.duration / 50) {
    const double f = m.fraction_at(t);
    EXPECT_GE(f, last - 1e-12);
    last = f;
  }
  EXPECT_NEAR(m.fraction_at(m.duration), 1.0, 1e-12);
}

TEST(Motion, StraightLineIsCheckedAtEveryMillimetre) {
  const Arm& a = arm();
  const robot::Joints start = a.planner.plan(a.home, a.tool_down({-30, 0, 60}, 0), robot::MotionKind::Joint, "a").path.back();
  const robot::PlannedMotion m = a.planner.plan(start, a.tool_down({30, 0, 60}, 0), robot::MotionKind::Straight, "line", 50);
  EXPECT_GE(m.path.size(), 60u);  // 60 mm at 1 mm steps
  // Every sample lies on the line.
  const Pose p0 = a.arm.forward(m.path.front()), p1 = a.arm.forward(m.path.back());
  const Eigen::Vector3d d = (p1.topRightCorner<3, 1>() - p0.topRightCorner<3, 1>()).normalized();
  for (const auto& q : m.path) {
    const Eigen::Vector3d p = a.arm.forward(q).topRightCorner<3, 1>() - p0.topRightCorner<3, 1>();
    EXPECT_LT((p - p.dot(d) * d).norm(), 0.05);
  }
  EXPECT_NEAR(m.duration, robot::trapezoid_time(60.0, 50.0, a.limits.linear_acceleration), 0.05);
}

TEST(Motion, AStraightLineWhoseEndsAreFineButWhoseMiddleIsNotIsRefused) {
  // From one side of the base to the other, straight through the column the arm stands on: both
  // ends reachable, the line between them not (it passes over the base, the wrist singular).
  const Arm& a = arm();
  Pose left = Pose::Identity(), right = Pose::Identity();
  left.topLeftCorner<3, 3>() = right.topLeftCorner<3, 3>() =
      Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  left.topRightCorner<3, 1>() = Eigen::Vector3d(-350, 100, 350);
  right.topRightCorner<3, 1>() = Eigen::Vector3d(350, 100, 350);
  const auto ql = a.planner.solve(left, a.home);
  ASSERT_TRUE(ql);
  ASSERT_TRUE(a.planner.solve(right, *ql));
  try {
    a.planner.plan(*ql, right, robot::MotionKind::Straight, "across the base");
    FAIL() << "the line should be refused";
  } catch (const robot::MotionError& e) {
    EXPECT_EQ(e.command(), "across the base");
    EXPECT_NE(std::string(e.what()).find("% of the way"), std::string::npos) << e.what();
  }
  // A joint move between the same ends is fine.
  EXPECT_NO_THROW(a.planner.plan(*ql, right, robot::MotionKind::Joint, "around"));
}

TEST(Motion, MovesIntoTheTableAreRefused) {
  const Arm& a = arm();
  try {
    a.planner.plan(a.home, a.tool_down({0, 0, -5}, 0), robot::MotionKind::Joint, "into the table");
    FAIL();
  } catch (const robot::MotionError& e) {
    EXPECT_EQ(e.command(), "into the table");
    EXPECT_NE(std::string(e.what()).find("table"), std::string::npos) << e.what();
  }
  // The wrist's camera would hit the table long before the tool: a tool pose 10 mm up but tilted
  // 80 degrees puts the camera housing below the table.
  const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(80 * std::numbers::pi / 180, Eigen::Vector3d::UnitY()))
                                   .toRotationMatrix();
  const Pose tilted = a.built.robot_from_world * make_pose(tilt, Eigen::Vector3d(0, 0, 10)) * rigid_inverse(a.built.flange_from_tool);
  std::string why;
  const auto q = a.planner.solve(tilted, a.home);
  if (q) EXPECT_FALSE(a.planner.clear_of_table(*q, &why));
}

TEST(Motion, UnreachablePosesAreNamed) {
  const Arm& a = arm();
  try {
    a.planner.plan(a.home, a.tool_down({900, 0, 50}, 0), robot::MotionKind::Joint, "approach");
    FAIL();
  } catch (const robot::MotionError& e) {
    EXPECT_EQ(e.command(), "approach");
    EXPECT_NE(std::string(e.what()).find("out of reach"), std::string::npos);
  }
}

TEST(Motion, IkTakesTheBranchNearestTheCurrentJoints) {
  const Arm& a = arm();
  const robot::Joints q0 = a.planner.plan(a.home, a.tool_down({0, 0, 80}, 0), robot::MotionKind::Joint, "a").path.back();
  // A small move from there stays on the same branch: every joint changes a little.
  const auto q1 = a.planner.solve(a.tool_down({5, 5, 85}, 3), q0);
  ASSERT_TRUE(q1);
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs((*q1)[i] - q0[i]), 0.2) << "joint " << i;
}

TEST(Motion, TheJawsTwinKeepsTheLastJointInRange) {
  // A grasp whose yaw needs joint 6 past its limit from here is reachable as its 180-degree twin.
  const Arm& a = arm();
  int flipped_only = 0;
  for (double yaw = -180; yaw < 180; yaw += 15) {
    const Pose w = make_pose((Eigen::AngleAxisd(yaw * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX())).toRotationMatrix(),
                             Eigen::Vector3d(0, 0, 30));
    const auto direct = a.planner.solve(a.built.robot_from_world * w * rigid_inverse(a.built.flange_from_tool), a.home);
    const auto twin = a.planner.solve(a.built.robot_from_world * robot::jaw_flipped(w) * rigid_inverse(a.built.flange_from_tool), a.home);
    EXPECT_TRUE(direct || twin) << "yaw " << yaw;
    if (!direct && twin) ++flipped_only;
    // The twin closes along the opposite direction: the same pair of surfaces.
    const Eigen::Vector3d y_twin = robot::jaw_flipped(w).block<3, 1>(0, 1), y = w.block<3, 1>(0, 1);
    EXPECT_NEAR(y_twin.dot(y), -1.0, 1e-12);
  }
  RecordProperty("yaws_needing_the_twin", flipped_only);
}

TEST(Motion, Pose6RoundTrips) {
  for (const robot::Pose6& p : {robot::Pose6{400, 10, 250, 180, 0, 90}, robot::Pose6{-20, 300, 100, 30, -60, -170},
                                robot::Pose6{0, 0, 0, 10, 20, 30}}) {
    const robot::Pose6 back = robot::pose6_of(robot::pose_of(p));
    const Pose a = robot::pose_of(p), b = robot::pose_of(back);
    EXPECT_LT((a - b).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace beamgrasp
