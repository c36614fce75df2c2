#include "robot/cycle/aimed_sweeps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "robot/cycle/extra_views.hpp"
#include "robot/view_candidates.hpp"

namespace beamgrasp::robot {

std::vector<size_t> objects_to_aim_at(const std::vector<SceneObject>& objects, const AimedSweepSettings& s) {
  std::vector<size_t> out;
  for (size_t k = 0; k < objects.size(); ++k)
    if (objects[k].status == ObjectStatus::Ambiguous && objects[k].views_needing != 0) out.push_back(k);
  std::stable_sort(out.begin(), out.end(),
                   [&](size_t a, size_t b) { return objects[a].volume_mm3 > objects[b].volume_mm3; });
  if (out.size() > size_t(std::max(0, s.max_sweeps))) out.resize(size_t(std::max(0, s.max_sweeps)));
  return out;
}

double aimed_sweep_raise(const SceneObject& target, const SweepReach& reach, const AimedSweepSettings& s) {
  if (!reach.visible_height_mm) return 0.0;
  constexpr double kCutWithinMm = 2.5;  // a beam and a half of the 2 mm grid
  const bool cut = target.hi.z() >= reach.ceiling_mm - kCutWithinMm && reach.full_top_mm > reach.ceiling_mm;
  const double wanted = (cut ? reach.full_top_mm : target.hi.z()) + s.top_margin_mm;
  return std::max(0.0, wanted - *reach.visible_height_mm);
}

std::vector<ViewCandidate> aimed_sweep_candidates(const AcquisitionPlan& plan_in, const SceneObject& target,
                                                  const std::string& name, const AimedSweepSettings& s,
                                                  double raise_mm) {
  AcquisitionPlan plan = plan_in;
  plan.scan_height += raise_mm;
  const Eigen::Vector3d centre = 0.5 * (target.lo + target.hi);
  const Eigen::Vector3d extent = target.hi - target.lo;
  std::vector<ViewCandidate> out;
  for (double heading : s.headings_deg) {
    // The footprint's bounds measured along the turned direction, and the margin past each end.
    const double h = heading * std::numbers::pi / 180.0;
    const double half_span = 0.5 * (std::abs(extent.x() * std::cos(h)) + std::abs(extent.y() * std::sin(h))) + s.margin_mm;
    ViewCandidate v;
    v.kind = ViewCandidate::Kind::LaserSweep;
    char b[120];
    std::snprintf(b, sizeof b, "aimed sweep over %s, heading %.0f, %.0f mm higher", name.c_str(), heading, raise_mm);
    v.name = b;
    v.poses = turned_sweep(plan, centre, half_span, heading, 0.0);
    out.push_back(std::move(v));
  }
  return out;
}

namespace {

// The slab test: whether the segment a + t (b - a), t in [0, 1], meets the box [lo, hi].
bool segment_meets_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& lo,
                       const Eigen::Vector3d& hi) {
  double t0 = 0, t1 = 1;
  const Eigen::Vector3d d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (a[i] < lo[i] || a[i] > hi[i]) return false;
      continue;
    }
    double u = (lo[i] - a[i]) / d[i], w = (hi[i] - a[i]) / d[i];
    if (u > w) std::swap(u, w);
    t0 = std::max(t0, u);
    t1 = std::min(t1, w);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

bool sight_blocked(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const std::vector<SceneObject>& objects,
                   size_t except) {
  for (size_t k = 0; k < objects.size(); ++k) {
    if (k == except || objects[k].status == ObjectStatus::Phantom) continue;
    if (segment_meets_box(from, to, objects[k].lo, objects[k].hi)) return true;
  }
  return false;
}

std::vector<ViewCandidate> choose_aimed_sweeps(const Rig& rig, const Joints& from, const AcquisitionPlan& plan,
                                               const std::vector<SceneObject>& objects, const SweepReach& reach,
                                               const std::optional<Eigen::Vector3d>& light_in_camera, double speed,
                                               const AimedSweepSettings& s, std::vector<std::string>* why) {
  std::vector<ViewCandidate> chosen;
  if (!s.enabled) return chosen;
  for (size_t target : objects_to_aim_at(objects, s)) {
    const SceneObject& o = objects[target];
    const std::string name = "object " + std::to_string(target);
    // Raised as far as the object needs; where the arm reaches no heading so high, half as high,
    // then at the plan's own height (the stripe then sees less of a tall object, but sees it).
    const double raise = aimed_sweep_raise(o, reach, s);
    std::vector<ViewCandidate> reached;
    for (const double r : {raise, 0.5 * raise, 0.0}) {
      reached = reachable_candidates(rig, from, aimed_sweep_candidates(plan, o, name, s, r), speed);
      if (!reached.empty() || r == 0.0) break;
    }
    const Eigen::Vector3d top(0.5 * (o.lo.x() + o.hi.x()), 0.5 * (o.lo.y() + o.hi.y()), o.hi.z());
    const ViewCandidate* pick = nullptr;
    bool clear = false;
    for (const ViewCandidate& v : reached) {
      const Pose world_from_camera = rigid_inverse(v.poses[v.poses.size() / 2]);
      const Eigen::Vector3d camera = world_from_camera.topRightCorner<3, 1>();
      bool blocked = sight_blocked(camera, top, objects, target);
      if (light_in_camera)
        blocked = blocked || sight_blocked(transform_point(world_from_camera, *light_in_camera), top, objects, target);
      if (!pick) pick = &v;
      if (!blocked) {
        pick = &v;
        clear = true;
        break;
      }
    }
    if (why) {
      if (!pick)
        why->push_back(name + ": no aimed sweep the arm reaches (" + std::to_string(s.headings_deg.size()) + " headings tried)");
      else
        why->push_back(name + ": " + pick->name + (clear ? "" : " (every sweep reached sees it past a neighbour)"));
    }
    if (pick) chosen.push_back(*pick);
  }
  return chosen;
}

}  // namespace beamgrasp::robot
