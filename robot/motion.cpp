#include "robot/motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include <Eigen/Geometry>

#include "engine/grasp/grasp.hpp"
#include "robot/serial/robot_error.hpp"

namespace beamgrasp::robot {

namespace {

std::string joints_text(const Joints& q) {
  std::ostringstream os;
  os.precision(1);
  os << std::fixed << "joints (deg)";
  for (double v : q) os << " " << v * 180.0 / std::numbers::pi;
  return os.str();
}

double joint_distance(const Joints& a, const Joints& b) {
  double d = 0;
  for (int i = 0; i < 6; ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

double trapezoid_time(double d, double v, double a) {
  if (d <= 0) return 0;
  if (d <= v * v / a) return 2.0 * std::sqrt(d / a);  // triangle: never reaches v
  return d / v + v / a;
}

double trapezoid_distance(double t, double d, double v, double a) {
  const double total = trapezoid_time(d, v, a);
  if (t <= 0) return 0;
  if (t >= total) return d;
  const double peak = std::min(v, std::sqrt(d * a));  // speed at the top of the profile
  const double ramp = peak / a;
  if (t < ramp) return 0.5 * a * t * t;
  if (t > total - ramp) {
    const double r = total - t;
    return d - 0.5 * a * r * r;
  }
  return 0.5 * a * ramp * ramp + peak * (t - ramp);
}

double joint_move_seconds(const MotionLimits& limits, const Joints& from, const Joints& to, double* accel_time) {
  // All joints share one normalised trapezoid, limited by the joint that needs longest.
  const double f = limits.speed_fraction;
  double v = 1e9, a = 1e9;
  for (int i = 0; i < 6; ++i) {
    const double d = std::abs(to[i] - from[i]);
    if (d < 1e-12) continue;
    v = std::min(v, f * limits.max_velocity[i] / d);
    a = std::min(a, f * limits.max_acceleration[i] / d);
  }
  if (accel_time) *accel_time = 0;
  if (v >= 1e9) return 0;
  if (accel_time) *accel_time = std::min(v, std::sqrt(a)) / a;
  return trapezoid_time(1.0, v, a);
}

Pose jaw_flipped(const Pose& world_from_tool) {
  Pose flip = Pose::Identity();
  flip.topLeftCorner<3, 3>() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return world_from_tool * flip;
}

FlangeBody default_flange_body(const Pose& flange_from_camera, const Pose& flange_from_laser,
                               const Pose& flange_from_tool, double max_opening, const MotionLimits& limits) {
  FlangeBody body;
  auto box = [&](const Pose& frame, const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double clearance) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d c = corner(Box{centre, half}, k);
      body.points.push_back(transform_point(frame, c));
      body.clearance.push_back(clearance);
    }
  };
  // Camera body behind its lens (40 x 40 x 60 mm), laser housing (20 x 20 x 50 mm behind its
  // window), gripper palm (80 x 50 mm, up to 45 mm behind the jaw tips), fingers open.
  box(flange_from_camera, {0, 0, -30}, {20, 20, 30}, limits.housing_clearance_mm);
  box(flange_from_laser, {0, 0, -25}, {10, 10, 25}, limits.housing_clearance_mm);
  const double palm_back = 45.0;
  box(flange_from_tool, {0, 0, -palm_back - 20}, {25, 40, 20}, limits.housing_clearance_mm);
  body.inward.assign(body.points.size(), Eigen::Vector3d::Zero());
  body.open_at = max_opening;
  const Eigen::Vector3d tool_y = flange_from_tool.topLeftCorner<3, 3>().col(1);
  for (double side : {-1.0, 1.0}) {
    box(flange_from_tool, {0, side * (max_opening / 2 + 2.5), -palm_back / 2}, {10, 2.5, palm_back / 2},
        limits.finger_clearance_mm);
    body.inward.resize(body.points.size(), -0.5 * side * tool_y);  // each finger moves half the gap
  }
  return body;
}

Eigen::Vector3d FlangeBody::point(size_t i, double opening) const {
  if (opening <= 0 || inward.empty()) return points[i];
  return points[i] + (open_at - opening) * inward[i];
}

MotionPlanner::MotionPlanner(const ArmKinematics& arm, const Pose& robot_from_world, FlangeBody body,
                             MotionLimits limits)
    : arm_(arm), world_from_robot_(rigid_inverse(robot_from_world)), body_(std::move(body)), limits_(limits) {}

std::optional<Joints> MotionPlanner::solve(const Pose& target, const Joints& current, int random_seeds) const {
  // The LMA solver converges to the branch nearest its seed: seed with the current joints first,
  // then with the wrist flipped and the elbow and shoulder variants, and keep the nearest.
  std::vector<Joints> seeds{current};
  Joints flip = current;
  flip[3] = std::remainder(flip[3] + std::numbers::pi, 2 * std::numbers::pi);
  flip[4] = -flip[4];
  flip[5] = std::remainder(flip[5] + std::numbers::pi, 2 * std::numbers::pi);
  seeds.push_back(flip);
  // Then seeds facing the target, elbow up, wrist either way, at a few forearm rolls.
  const double j1 = std::atan2(target(1, 3), target(0, 3));
  for (double j4 : {0.0, 1.5, -1.5})
    for (double j5 : {0.8, -0.8})
      for (const auto& [j2, j3] : {std::pair{0.3, 0.9}, std::pair{-0.2, 1.4}, std::pair{0.7, 0.3}})
        seeds.push_back(Joints{j1, j2, j3, j4, j5, current[5]});
  // Last, a fixed pseudo-random spread over the joint ranges (deterministic: a fixed generator).
  std::mt19937 rng(12345);
  for (int k = 0; k < random_seeds; ++k) {
    Joints q;
    for (int i = 0; i < 6; ++i)
      q[i] = std::uniform_real_distribution<double>(arm_.lower()[i], arm_.upper()[i])(rng);
    seeds.push_back(q);
  }
  std::optional<Joints> best;
  double best_d = 1e9;
  for (const Joints& seed : seeds) {
    const auto q = arm_.inverse(target, seed);
    if (!q) continue;
    double d = 0;
    for (int i = 0; i < 6; ++i) d += std::abs((*q)[i] - current[i]);
    if (d < best_d) best = q, best_d = d;
    if (d < 1e-3 || (&seed == &seeds.front() && joint_distance(*q, current) < 0.5)) break;
  }
  return best;
}

bool MotionPlanner::clear_of_table(const Joints& q, std::string* why, double jaw_opening) const {
  const std::vector<Eigen::Vector3d> origins = arm_.segment_origins(q);
  // The link centre lines, from the shoulder on (the base stands on the table).
  for (size_t s = 2; s + 1 < origins.size(); ++s) {
    const Eigen::Vector3d a = transform_point(world_from_robot_, origins[s]);
    const Eigen::Vector3d b = transform_point(world_from_robot_, origins[s + 1]);
    for (int k = 0; k <= 4; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (k / 4.0);
      if (p.z() < limits_.link_clearance_mm) {
        if (why) *why = "arm link " + std::to_string(s) + " comes within " + std::to_string(int(p.z())) +
                        " mm of the table";
        return false;
      }
    }
  }
  const Pose world_from_flange = world_from_robot_ * arm_.forward(q);
  for (size_t i = 0; i < body_.points.size(); ++i) {
    const double z = transform_point(world_from_flange, body_.point(i, jaw_opening)).z();
    if (z < body_.clearance[i]) {
      if (why) *why = "the wrist (camera, laser or gripper) comes " + std::to_string(z) + " mm from the table";
      return false;
    }
  }
  return true;
}

PlannedMotion MotionPlanner::plan(const Joints& from, const Pose& target, MotionKind kind, const std::string& name,
                                  double speed_mm_s, double jaw_opening) const {
  auto fail = [&](const std::string& why) { throw MotionError(name, joints_text(from), why); };
  PlannedMotion m;
  m.kind = kind;
  const auto goal = solve(target, from);
  if (!goal) fail("the pose is out of reach within the joint limits");
  const double f = limits_.speed_fraction;
  std::string why;
  if (kind == MotionKind::Joint) {
    const double span = joint_distance(from, *goal);
    const int n = std::max(1, int(std::ceil(span / limits_.joint_step_rad)));
    for (int k = 0; k <= n; ++k) {
      const double s = double(k) / n;
      Joints q;
      for (int i = 0; i < 6; ++i) q[i] = from[i] + s * ((*goal)[i] - from[i]);
      if (!clear_of_table(q, &why, jaw_opening)) fail(why + " on the way");
      m.path.push_back(q);
      m.s.push_back(s);
    }
    m.duration = joint_move_seconds(limits_, from, *goal, &m.accel_time);
    return m;
  }
  // Straight line: position linear, orientation slerped, sampled every step_mm and step_deg, each
  // sample solved from the one before so the branch cannot change along the way.
  const Pose start = arm_.forward(from);
  const Eigen::Vector3d p0 = start.topRightCorner<3, 1>(), p1 = target.topRightCorner<3, 1>();
  const Eigen::Quaterniond r0(Eigen::Matrix3d(start.topLeftCorner<3, 3>()));
  const Eigen::Quaterniond r1(Eigen::Matrix3d(target.topLeftCorner<3, 3>()));
  const double length = (p1 - p0).norm();
  const double angle = r0.angularDistance(r1) * 180.0 / std::numbers::pi;
  const int n = std::max(1, int(std::ceil(std::max(length / limits_.step_mm, angle / limits_.step_deg))));
  Joints q = from;
  m.path.push_back(q);
  m.s.push_back(0);
  double joint_limited_time = 0;
  for (int k = 1; k <= n; ++k) {
    const double s = double(k) / n;
    Pose p = Pose::Identity();
    p.topLeftCorner<3, 3>() = r0.slerp(s, r1).toRotationMatrix();
    p.topRightCorner<3, 1>() = p0 + s * (p1 - p0);
    const auto next = arm_.inverse(p, q);
    if (!next) fail("the straight line leaves the joint limits at " + std::to_string(int(100 * s)) + "% of the way");
    const double jump = joint_distance(*next, q);
    const double step = std::max(length / n / limits_.step_mm, 1e-9);
    if (jump > limits_.max_joint_jump_rad * std::max(step, 1.0))
      fail("the straight line passes a singularity or changes branch at " + std::to_string(int(100 * s)) +
           "% of the way (a joint jumps " + std::to_string(jump * 180.0 / std::numbers::pi) + " deg)");
    if (!clear_of_table(*next, &why, jaw_opening)) fail(why + " along the line");
    double step_time = 0;
    for (int i = 0; i < 6; ++i) step_time = std::max(step_time, std::abs((*next)[i] - q[i]) / (f * limits_.max_velocity[i]));
    joint_limited_time += step_time;
    q = *next;
    m.path.push_back(q);
    m.s.push_back(s);
  }
  const double v = speed_mm_s > 0 ? speed_mm_s : f * limits_.linear_speed;
  const double a = limits_.linear_acceleration;
  m.duration = std::max(trapezoid_time(std::max(length, 1e-9), v, a), joint_limited_time);
  m.accel_time = std::min(v, std::sqrt(length * a)) / a;
  if (length < 1e-9) m.duration = joint_limited_time;
  return m;
}

Joints PlannedMotion::at(double fraction) const {
  if (path.size() == 1 || fraction <= 0) return path.front();
  if (fraction >= 1) return path.back();
  const auto it = std::upper_bound(s.begin(), s.end(), fraction);
  const size_t k = size_t(it - s.begin());
  const double w = (fraction - s[k - 1]) / (s[k] - s[k - 1]);
  Joints q;
  for (int i = 0; i < 6; ++i) q[i] = path[k - 1][i] + w * (path[k][i] - path[k - 1][i]);
  return q;
}

double PlannedMotion::fraction_at(double t) const {
  if (duration <= 0 || t >= duration) return 1.0;
  if (t <= 0) return 0.0;
  // A trapezoid over s in [0, 1] lasting `duration` with ramps of accel_time: solve for its speed.
  const double ramp = std::min(accel_time, duration / 2);
  const double peak = 1.0 / (duration - ramp);  // area of the trapezoid is 1
  const double a = ramp > 0 ? peak / ramp : 0;
  if (t < ramp) return 0.5 * a * t * t;
  if (t > duration - ramp) {
    const double r = duration - t;
    return 1.0 - 0.5 * a * r * r;
  }
  return 0.5 * a * ramp * ramp + peak * (t - ramp);
}

}  // namespace beamgrasp::robot
