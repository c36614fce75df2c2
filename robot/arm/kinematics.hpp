// The arm: a URDF (read with urdfdom) turned into a KDL chain from `base` to `tool`; forward and
// inverse kinematics with KDL, joint limits from the URDF, every pose checked for reachability.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/pose.hpp"

namespace beamgrasp::robot {

using Joints = std::array<double, 6>;  // rad

class ArmKinematics {
 public:
  // Reads the URDF; throws InputError naming the file when it cannot be parsed or has no
  // six-joint chain from base_link to tip_link.
  ArmKinematics(const std::string& urdf_file, const std::string& base_link = "base",
                const std::string& tip_link = "tool");
  ~ArmKinematics();

  // base_from_tip at the joints (mm).
  Pose forward(const Joints& q) const;
  // Joints reaching base_from_tip (mm) within the limits, starting from `seed` (the IK branch
  // nearest the current joints); nullopt when no solution within tol_mm is found.
  // A pose the arm cannot reach is answered at once when out_of_reach() says so.
  std::optional<Joints> inverse(const Pose& base_from_tip, const Joints& seed, double tol_mm = 0.01) const;
  // KDL's Levenberg-Marquardt solve alone (up to 2000 iterations, which a pose out of reach uses up).
  std::optional<Joints> solve_numerically(const Pose& base_from_tip, const Joints& seed, double tol_mm = 0.01) const;
  // Whether no joints put the tip within tol_mm of base_from_tip: the wrist centre would lie
  // beyond the shoulder's reach. Exact on that side (never true for a pose inverse() could
  // solve); false for arms without a shoulder and a spherical wrist (no bound then).
  bool out_of_reach(const Pose& base_from_tip, double tol_mm = 0.01) const;
  // The shoulder-to-wrist-centre reach that out_of_reach() tests against (mm), where there is one.
  std::optional<double> reach_radius() const;
  bool within_limits(const Joints& q) const;
  // Each segment's frame origin in the base frame (mm), base first: the arm's links run between
  // them, so clearance checks test points along these.
  std::vector<Eigen::Vector3d> segment_origins(const Joints& q) const;
  // parent_from_child for a child reached from the parent through fixed joints only (the camera,
  // laser and tool frames on the flange); throws InputError naming the URDF when there is none.
  Pose fixed_frame(const std::string& parent, const std::string& child) const;
  const Joints& lower() const { return lower_; }
  const Joints& upper() const { return upper_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Joints lower_{}, upper_{};
};

// The default arm shipped with the project (robot/arm/crs_f3_like.urdf): the file in
// $BEAMGRASP_DATA_DIR, else PREFIX/share/beamgrasp beside an installed program, else the source
// tree. Throws InputError listing where it looked.
std::string default_arm_urdf();

}  // namespace beamgrasp::robot
