#include <gtest/gtest.h>

#include "engine/core/pose.hpp"

using namespace beamgrasp;

TEST(Pose, LookAtIsRigidAndLooksAtTarget) {
  const Eigen::Vector3d eye(100, -50, 200), target(5, 7, 3);
  const Pose p = look_at(eye, target);
  EXPECT_TRUE(is_rigid(p));
  const Eigen::Vector3d t = transform_point(p, target);
  EXPECT_NEAR(t.x(), 0, 1e-9);
  EXPECT_NEAR(t.y(), 0, 1e-9);
  EXPECT_GT(t.z(), 0);
  // Image down is world down.
  EXPECT_LT(rotate_vector(rigid_inverse(p), Eigen::Vector3d::UnitY()).z(), 0);
  EXPECT_TRUE((camera_centre(p) - eye).norm() < 1e-9);
}

TEST(Pose, RigidityCheckRejectsScaleAndReflection) {
  Pose p = Pose::Identity();
  EXPECT_TRUE(is_rigid(p));
  p(0, 0) = 1.0001;
  EXPECT_FALSE(is_rigid(p));
  p = Pose::Identity();
  p(2, 2) = -1;
  EXPECT_FALSE(is_rigid(p));
}
