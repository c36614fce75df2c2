#include "robot/cycle/extra_views.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <tbb/parallel_for.h>

#include "robot/cycle/camera_roll.hpp"
#include "robot/serial/errors.hpp"

namespace beamgrasp::robot {

namespace {

std::vector<Waypoint6> sweep_moves(const Rig& rig, const ViewCandidate& v, double speed) {
  return {{v.name + " start", rig.flange_for_camera(rigid_inverse(v.poses.front())), MotionKind::Joint},
          {v.name, rig.flange_for_camera(rigid_inverse(v.poses.back())), MotionKind::Straight, speed}};
}

}  // namespace

namespace {

// Whether the arm holds the flange at base_from_flange within its joint limits, on the branch
// nearest `from`, with everything on it clear of the table there.
bool holds(const Rig& rig, const Joints& from, const Pose& base_from_flange) {
  const auto q = rig.planner.solve(base_from_flange, from);
  return q && rig.planner.clear_of_table(*q);
}

}  // namespace

std::vector<ViewCandidate> reachable_candidates(const Rig& rig, const Joints& from,
                                                const std::vector<ViewCandidate>& candidates, double speed) {
  // Each candidate on its own (inverse kinematics from many seeds is the cost), kept in order.
  std::vector<std::optional<ViewCandidate>> reached(candidates.size());
  tbb::parallel_for(size_t(0), candidates.size(), [&](size_t k) {
    const ViewCandidate& c = candidates[k];
    if (c.poses.empty()) return;
    if (c.kind == ViewCandidate::Kind::Silhouette) {
      for (double roll : {0.0, 90.0, -90.0, 180.0}) {
        const Pose camera = rolled_about_optical_axis(c.poses.front(), roll);
        if (!holds(rig, from, rig.flange_for_camera(rigid_inverse(camera)))) continue;
        ViewCandidate v = c;
        v.poses = {camera};
        reached[k] = std::move(v);
        return;
      }
      return;
    }
    // A sweep: its ends held, then the straight line checked in full (every frame lies on it).
    if (!holds(rig, from, rig.flange_for_camera(rigid_inverse(c.poses.front()))) ||
        !holds(rig, from, rig.flange_for_camera(rigid_inverse(c.poses.back()))))
      return;
    for (int dir = 0; dir < 2; ++dir) {
      ViewCandidate v = c;
      if (dir == 1) std::reverse(v.poses.begin(), v.poses.end());
      try {
        check_moves(rig, from, sweep_moves(rig, v, speed));
        reached[k] = std::move(v);
        return;
      } catch (const MotionError&) {
      }
    }
  });
  std::vector<ViewCandidate> out;
  for (auto& r : reached)
    if (r) out.push_back(std::move(*r));
  return out;
}

std::vector<Waypoint6> extra_view_moves(const Rig& rig, const std::vector<ViewCandidate>& chosen, double speed) {
  std::vector<Waypoint6> moves;
  for (const ViewCandidate& v : chosen) {
    if (v.poses.empty()) continue;
    if (v.kind == ViewCandidate::Kind::Silhouette)
      moves.push_back({v.name, rig.flange_for_camera(rigid_inverse(v.poses.front())), MotionKind::Joint});
    else
      for (Waypoint6& w : sweep_moves(rig, v, speed)) moves.push_back(std::move(w));
  }
  return moves;
}

std::vector<ViewCandidate> in_motion_order(std::vector<ViewCandidate> chosen, const Eigen::Vector3d& centre) {
  auto azimuth = [&](const ViewCandidate& v) {
    const Eigen::Vector3d eye = camera_centre(v.poses[v.poses.size() / 2]);
    return std::atan2(eye.y() - centre.y(), eye.x() - centre.x());
  };
  std::stable_sort(chosen.begin(), chosen.end(),
                   [&](const ViewCandidate& a, const ViewCandidate& b) { return azimuth(a) < azimuth(b); });
  return chosen;
}

double extra_views_motion_s(const Rig& rig, const Joints& from, const std::vector<ViewCandidate>& chosen,
                            double speed) {
  const Pose home = rig.planner.arm().forward(from);
  Joints q = from;
  double seconds = 0;
  auto go = [&](const Waypoint6& w) {
    try {
      const PlannedMotion m = rig.planner.plan(q, w.base_from_flange, w.kind, w.name, w.speed_mm_s);
      q = m.path.back();
      seconds += m.duration;
    } catch (const MotionError&) {
      // Through the rest pose instead (throws when even that move is refused).
      const PlannedMotion back = rig.planner.plan(q, home, MotionKind::Joint, "back to rest");
      const PlannedMotion m = rig.planner.plan(from, w.base_from_flange, w.kind, w.name, w.speed_mm_s);
      q = m.path.back();
      seconds += back.duration + m.duration;
    }
  };
  for (const Waypoint6& w : extra_view_moves(rig, chosen, speed)) go(w);
  go({"back to rest", home, MotionKind::Joint});
  return seconds;
}

}  // namespace beamgrasp::robot
