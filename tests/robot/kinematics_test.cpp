// The arm's URDF through urdfdom and KDL agrees with the modified-DH table it was written from;
// inverse kinematics returns to the same pose within the joint limits.
#include <gtest/gtest.h>
#include <numbers>

#include <cmath>
#include <cstdio>
#include <random>

#include "base/error.hpp"
#include "robot/arm/kinematics.hpp"

using namespace beamgrasp;
using namespace beamgrasp::robot;

namespace {

// Craig's modified DH, computed independently of the URDF: T = RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
// rows: how many of the table's rows (5: the wrist centre's frame, where the last three axes meet).
Pose dh_forward(const Joints& q, int rows_used = 6) {
  const double rows[6][4] = {{0, 0, 330, 0}, {-90, 0, 0, -90}, {0, 305, 0, -90}, {-90, 0, 330, 0}, {90, 0, 0, 0}, {-90, 0, 76, 180}};
  Pose t = Pose::Identity();
  for (int i = 0; i < rows_used; ++i) {
    const double alpha = rows[i][0] * std::numbers::pi / 180, a = rows[i][1], d = rows[i][2], theta = q[i] + rows[i][3] * std::numbers::pi / 180;
    Pose rx = Pose::Identity(), tx = Pose::Identity(), rz = Pose::Identity(), tz = Pose::Identity();
    rx.topLeftCorner<3, 3>() = Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()).toRotationMatrix();
    tx(0, 3) = a;
    rz.topLeftCorner<3, 3>() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    tz(2, 3) = d;
    t = t * rx * tx * rz * tz;
  }
  if (rows_used < 6) return t;
  Pose tool = Pose::Identity();
  tool(2, 3) = 180;  // the tool frame, 180 mm out along the flange's z
  return t * tool;
}

}  // namespace

TEST(ArmKinematics, UrdfChainMatchesTheDhTable) {
  const ArmKinematics arm(default_arm_urdf());
  std::mt19937 rng(3);
  for (int n = 0; n < 50; ++n) {
    Joints q;
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(arm.lower()[i], arm.upper()[i])(rng);
    const Pose a = arm.forward(q), b = dh_forward(q);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-6) << n;
  }
  EXPECT_NEAR(arm.upper()[1], 90 * std::numbers::pi / 180, 1e-9);
}

TEST(ArmKinematics, InverseReturnsToThePoseWithinTheLimits) {
  const ArmKinematics arm(default_arm_urdf());
  std::mt19937 rng(5);
  int solved = 0;
  for (int n = 0; n < 40; ++n) {
    Joints q;
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(0.7 * arm.lower()[i], 0.7 * arm.upper()[i])(rng);
    const Pose target = arm.forward(q);
    Joints seed = q;
    for (double& s : seed) s += 0.1;  // start near the current joints (the nearest branch)
    const auto sol = arm.inverse(target, seed);
    if (!sol) continue;
    ++solved;
    EXPECT_TRUE(arm.within_limits(*sol));
    EXPECT_LT((arm.forward(*sol) - target).cwiseAbs().maxCoeff(), 0.01);
  }
  EXPECT_GE(solved, 36);
}

TEST(ArmKinematics, FarPoseIsUnreachableAndBadFilesAreNamed) {
  const ArmKinematics arm(default_arm_urdf());
  Pose far = Pose::Identity();
  far(0, 3) = 3000;  // three metres out: beyond the 1.2 m reach
  EXPECT_FALSE(arm.inverse(far, Joints{}));
  try {
    ArmKinematics bad("/nonexistent/arm.urdf");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/arm.urdf"), std::string::npos);
  }
}

// The reach test that answers far poses at once must never refuse a pose the solver can reach,
// and must be near tight: the shoulder (0, 0, 330) to the wrist centre is 305 + 330 mm at most.
TEST(ArmKinematics, OutOfReachNeverRefusesASolvablePoseAndIsTight) {
  const ArmKinematics arm(default_arm_urdf());
  ASSERT_TRUE(arm.reach_radius());
  EXPECT_NEAR(*arm.reach_radius(), 635.0, 1e-6);
  const Eigen::Vector3d shoulder(0, 0, 330);
  // The wrist centre in the tool frame, from the DH table.
  const Eigen::Vector3d wrist_in_tool = transform_point(rigid_inverse(dh_forward(Joints{})), dh_forward(Joints{}, 5).topRightCorner<3, 1>());
  std::mt19937 rng(11);
  double farthest = 0;
  for (int n = 0; n < 3000; ++n) {
    Joints q;
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(arm.lower()[i], arm.upper()[i])(rng);
    if (n == 0) q = Joints{0, 0, -std::numbers::pi / 2, 0, 0, 0};  // the elbow straight: full stretch
    const Pose t = arm.forward(q);
    EXPECT_FALSE(arm.out_of_reach(t)) << n;
    farthest = std::max(farthest, (transform_point(t, wrist_in_tool) - shoulder).norm());
  }
  EXPECT_NEAR(farthest, 635.0, 0.01) << "the straight elbow should reach the full length";
  // Poses with the wrist centre in a shell about the reach, at random orientations: where the
  // test says out of reach, the solver finds nothing either, from any seed.
  int refused = 0, kept = 0;
  for (int n = 0; n < 40; ++n) {
    const Eigen::Vector3d dir = Eigen::Vector3d(std::normal_distribution<double>()(rng), std::normal_distribution<double>()(rng),
                                                std::abs(std::normal_distribution<double>()(rng)))
                                    .normalized();
    const double r = 635.0 + std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
    const Eigen::Quaterniond rot = Eigen::Quaterniond::UnitRandom();
    Pose t = Pose::Identity();
    t.topLeftCorner<3, 3>() = rot.toRotationMatrix();
    t.topRightCorner<3, 1>() = shoulder + r * dir - t.topLeftCorner<3, 3>() * wrist_in_tool;
    if (!arm.out_of_reach(t)) {
      ++kept;
      continue;
    }
    ++refused;
    EXPECT_GT(r, 635.0) << n;
    for (const Joints& seed : {Joints{}, Joints{std::atan2(dir.y(), dir.x()), 0.3, 0.9, 0, 0.8, 0}})
      EXPECT_FALSE(arm.solve_numerically(t, seed)) << n << ": the solver reached a pose the test refused";
  }
  std::printf("%d refused, %d kept\n", refused, kept);
  EXPECT_GT(refused, 5);
  EXPECT_GT(kept, 5);
}
