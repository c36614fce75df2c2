#include "robot/arm/kinematics.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/QR>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <spdlog/spdlog.h>
#include <urdf_parser/urdf_parser.h>

#include "base/error.hpp"

namespace beamgrasp::robot {

namespace {

KDL::Frame to_kdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

}  // namespace

// An exact test that a pose is out of reach, so that inverse() need not let the solver iterate to
// its limit to find that out: in a choice of next-best views, failed solves from far poses were
// 80% of the inverse kinematics' time. It exists for arms whose first two axes meet (the shoulder)
// and whose last three meet (a spherical wrist, whose centre is fixed in the tip frame). Joints 1
// and 2 turn about the shoulder; joint 3 turns the wrist centre about a point on its own axis,
// which joint 2 carries at a fixed distance: so the wrist centre lies within `radius` of the
// shoulder whatever the joints.
struct ReachBound {
  Eigen::Vector3d wrist_in_tip;  // mm
  Eigen::Vector3d shoulder;      // mm, base frame
  double radius = 0;             // mm
};

struct ArmKinematics::Impl {
  KDL::Chain chain;
  urdf::ModelInterfaceSharedPtr model;
  std::string file;
  std::optional<ReachBound> reach;
};

namespace {
Pose to_pose(const KDL::Frame& f) {
  Pose p = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p(r, c) = f.M(r, c);
    p(r, 3) = 1000.0 * f.p[r];  // URDF metres -> mm
  }
  return p;
}

struct Axis {
  Eigen::Vector3d point, direction;  // base frame, mm; unit direction
};

// Each revolute joint's axis in the base frame at q.
std::vector<Axis> joint_axes(const KDL::Chain& chain, const Joints& q) {
  std::vector<Axis> out;
  KDL::Frame f = KDL::Frame::Identity();
  int j = 0;
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
    const KDL::Segment& seg = chain.getSegment(s);
    const bool moves = seg.getJoint().getType() != KDL::Joint::None;
    if (moves) {
      const KDL::Vector p = f * seg.getJoint().JointOrigin(), d = f.M * seg.getJoint().JointAxis();
      out.push_back({1000.0 * Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Vector3d(d[0], d[1], d[2]).normalized()});
    }
    f = f * seg.pose(moves ? q[size_t(j++)] : 0.0);
  }
  return out;
}

// The point nearest all the axes (least squares), and its largest distance to any of them.
std::pair<Eigen::Vector3d, double> nearest_point(const std::vector<Axis>& axes) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const Axis& x : axes) {
    const Eigen::Matrix3d off = Eigen::Matrix3d::Identity() - x.direction * x.direction.transpose();
    a += off;
    b += off * x.point;
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
  double worst = 0;
  for (const Axis& x : axes)
    worst = std::max(worst, ((c - x.point) - (c - x.point).dot(x.direction) * x.direction).norm());
  return {c, worst};
}

// The arm's reach bound, or none when its first two or last three axes do not meet. Checked on
// fixed pseudo-random joints before it is trusted.
std::optional<ReachBound> reach_bound(const KDL::Chain& chain, const Joints& lower, const Joints& upper,
                                      const std::function<Pose(const Joints&)>& forward) {
  constexpr double kMeet = 1e-6;  // mm
  const Joints zero{};
  const std::vector<Axis> axes = joint_axes(chain, zero);
  const auto [shoulder, shoulder_gap] = nearest_point({axes[0], axes[1]});
  const auto [wrist, wrist_gap] = nearest_point({axes[3], axes[4], axes[5]});
  if (shoulder_gap > kMeet || wrist_gap > kMeet) return std::nullopt;
  // The point of the elbow's axis nearest the shoulder: link 2 carries it, and the wrist centre
  // turns about it (on this arm, where the upper arm ends).
  const Axis& elbow = axes[2];
  const Eigen::Vector3d on_elbow = elbow.point + (shoulder - elbow.point).dot(elbow.direction) * elbow.direction;
  ReachBound b;
  b.shoulder = shoulder;
  b.wrist_in_tip = transform_point(rigid_inverse(forward(zero)), wrist);
  b.radius = (on_elbow - shoulder).norm() + (wrist - on_elbow).norm();
  std::mt19937 rng(20261217);
  for (int k = 0; k < 200; ++k) {
    Joints q;
    for (size_t i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(lower[i], upper[i])(rng);
    const Eigen::Vector3d w = transform_point(forward(q), b.wrist_in_tip);
    const std::vector<Axis> at = joint_axes(chain, q);
    for (size_t i = 3; i < 6; ++i)
      if (((w - at[i].point) - (w - at[i].point).dot(at[i].direction) * at[i].direction).norm() > 1e-4) return std::nullopt;
    if ((w - b.shoulder).norm() > b.radius + 1e-6) return std::nullopt;
  }
  return b;
}
}  // namespace

std::string default_arm_urdf() {
  // An installed program finds its data beside it (PREFIX/bin/beamgrasp -> PREFIX/share/beamgrasp),
  // so it runs with the source and build trees gone; a build-tree program falls back to the source.
  const std::string name = "crs_f3_like.urdf";
  std::vector<std::filesystem::path> tried;
  if (const char* dir = std::getenv("BEAMGRASP_DATA_DIR"); dir && *dir) tried.push_back(std::filesystem::path(dir) / name);
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) tried.push_back(exe.parent_path().parent_path() / "share" / "beamgrasp" / name);
  tried.push_back(std::filesystem::path(BEAMGRASP_SOURCE_DIR) / "robot" / "arm" / name);
  for (const auto& p : tried)
    if (std::filesystem::is_regular_file(p, ec)) {
      spdlog::debug("arm URDF: {}", p.string());
      return p.string();
    }
  std::string list;
  for (const auto& p : tried) list += (list.empty() ? "" : ", ") + p.string();
  throw InputError(name, "the arm's URDF was not found (looked at " + list + "; BEAMGRASP_DATA_DIR names its folder)");
}

ArmKinematics::ArmKinematics(const std::string& file, const std::string& base, const std::string& tip)
    : impl_(std::make_unique<Impl>()) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(file);
  if (!model) throw InputError(file, "cannot parse the URDF");
  impl_->model = model;
  impl_->file = file;
  // Walk from the tip up to the base, then build the chain base -> tip (kdl_parser drags in ROS).
  std::vector<urdf::JointConstSharedPtr> joints;
  urdf::LinkConstSharedPtr link = model->getLink(tip);
  if (!link) throw InputError(file, "no link '" + tip + "'");
  while (link && link->name != base) {
    if (!link->parent_joint) throw InputError(file, "no chain from '" + base + "' to '" + tip + "'");
    joints.push_back(link->parent_joint);
    link = model->getLink(link->parent_joint->parent_link_name);
  }
  if (!link) throw InputError(file, "no chain from '" + base + "' to '" + tip + "'");
  int revolute = 0;
  for (auto it = joints.rbegin(); it != joints.rend(); ++it) {
    const auto& j = *it;
    const KDL::Frame origin = to_kdl(j->parent_to_joint_origin_transform);
    if (j->type == urdf::Joint::REVOLUTE) {
      if (revolute >= 6) throw InputError(file, "more than six revolute joints");
      const KDL::Vector axis(j->axis.x, j->axis.y, j->axis.z);
      impl_->chain.addSegment(
          KDL::Segment(j->child_link_name, KDL::Joint(j->name, origin.p, origin.M * axis, KDL::Joint::RotAxis), origin));
      lower_[revolute] = j->limits ? j->limits->lower : -std::numbers::pi;
      upper_[revolute] = j->limits ? j->limits->upper : std::numbers::pi;
      ++revolute;
    } else if (j->type == urdf::Joint::FIXED) {
      impl_->chain.addSegment(KDL::Segment(j->child_link_name, KDL::Joint(KDL::Joint::None), origin));
    } else {
      throw InputError(file, "joint '" + j->name + "' is neither revolute nor fixed");
    }
  }
  if (revolute != 6) throw InputError(file, "expected six revolute joints, found " + std::to_string(revolute));
  impl_->reach = reach_bound(impl_->chain, lower_, upper_, [this](const Joints& q) { return forward(q); });
}

ArmKinematics::~ArmKinematics() = default;

// KDL's joints cache their last pose in mutable members, so one chain must never be evaluated on
// two threads at once (eval runs cycles side by side; a shared chain gave sporadically wrong poses
// and "straight line leaves the joint limits"). Each call works on its own copy (a few segments).
Pose ArmKinematics::forward(const Joints& q) const {
  const KDL::Chain chain = impl_->chain;
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::JntArray jq(6);
  for (int i = 0; i < 6; ++i) jq(i) = q[i];
  KDL::Frame f;
  fk.JntToCart(jq, f);
  return to_pose(f);
}

std::vector<Eigen::Vector3d> ArmKinematics::segment_origins(const Joints& q) const {
  std::vector<Eigen::Vector3d> out{Eigen::Vector3d::Zero()};
  const KDL::Chain chain = impl_->chain;  // see forward()
  KDL::Frame f = KDL::Frame::Identity();
  int j = 0;
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
    const KDL::Segment& seg = chain.getSegment(s);
    const double angle = seg.getJoint().getType() == KDL::Joint::None ? 0.0 : q[j++];
    f = f * seg.pose(angle);
    out.push_back(1000.0 * Eigen::Vector3d(f.p[0], f.p[1], f.p[2]));
  }
  return out;
}

Pose ArmKinematics::fixed_frame(const std::string& parent, const std::string& child) const {
  Pose child_to_parent = Pose::Identity();  // parent_from_child, built from the child upwards
  urdf::LinkConstSharedPtr link = impl_->model->getLink(child);
  if (!link) throw InputError(impl_->file, "no link '" + child + "'");
  while (link->name != parent) {
    const auto& j = link->parent_joint;
    if (!j || j->type != urdf::Joint::FIXED)
      throw InputError(impl_->file, "no fixed joints from '" + parent + "' to '" + child + "'");
    child_to_parent = to_pose(to_kdl(j->parent_to_joint_origin_transform)) * child_to_parent;
    link = impl_->model->getLink(j->parent_link_name);
  }
  return child_to_parent;
}

bool ArmKinematics::within_limits(const Joints& q) const {
  for (int i = 0; i < 6; ++i)
    if (!(q[i] >= lower_[i] - 1e-9 && q[i] <= upper_[i] + 1e-9)) return false;
  return true;
}

bool ArmKinematics::out_of_reach(const Pose& target, double tol_mm) const {
  if (!impl_->reach) return false;
  const ReachBound& b = *impl_->reach;
  // A solution within tol_mm and 1e-4 of rotation (inverse()'s acceptance) puts the wrist centre
  // within this much of where the target puts it.
  const double slack = tol_mm + 1e-4 * b.wrist_in_tip.norm() + 1e-6;
  return (transform_point(target, b.wrist_in_tip) - b.shoulder).norm() > b.radius + slack;
}

std::optional<double> ArmKinematics::reach_radius() const {
  if (!impl_->reach) return std::nullopt;
  return impl_->reach->radius;
}

std::optional<Joints> ArmKinematics::inverse(const Pose& target, const Joints& seed, double tol_mm) const {
  if (out_of_reach(target, tol_mm)) return std::nullopt;
  return solve_numerically(target, seed, tol_mm);
}

std::optional<Joints> ArmKinematics::solve_numerically(const Pose& target, const Joints& seed, double tol_mm) const {
  const KDL::Chain chain = impl_->chain;  // see forward()
  KDL::ChainIkSolverPos_LMA ik(chain, 1e-10, 2000);
  KDL::Frame goal;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) goal.M(r, c) = target(r, c);
    goal.p[r] = target(r, 3) / 1000.0;
  }
  KDL::JntArray q0(6), q(6);
  for (int i = 0; i < 6; ++i) q0(i) = seed[i];
  const int rc = ik.CartToJnt(q0, goal, q);
  if (rc < 0) return std::nullopt;
  Joints out;
  for (int i = 0; i < 6; ++i) out[i] = std::remainder(q(i), 2 * std::numbers::pi);  // wrap to (-pi, pi]
  if (!within_limits(out)) return std::nullopt;
  const Pose reached = forward(out);
  const double err = (reached.topRightCorner<3, 1>() - target.topRightCorner<3, 1>()).norm();
  const double rot = (reached.topLeftCorner<3, 3>() - target.topLeftCorner<3, 3>()).norm();
  if (err > tol_mm || rot > 1e-4) return std::nullopt;
  return out;
}

}  // namespace beamgrasp::robot
