#include "robot/cycle/extra_views.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include <tbb/parallel_for.h>

#include "engine/observe/surface_evidence.hpp"
#include "robot/cycle/camera_roll.hpp"
#include "robot/cycle/pick.hpp"
#include "robot/serial/robot_error.hpp"

namespace beamgrasp::robot {

namespace {

// A sweep's two moves: a joint move to its first frame, the straight line to its last.
std::vector<Waypoint6> sweep_moves(const Rig& rig, const ViewCandidate& v, double speed) {
  return {{v.name + " start", rig.flange_for_camera(rigid_inverse(v.poses.front())), MotionKind::Joint},
          {v.name, rig.flange_for_camera(rigid_inverse(v.poses.back())), MotionKind::Straight, speed}};
}

// Whether the arm holds the flange at base_from_flange within its joint limits, on the branch
// nearest `from`, with everything on it clear of the table there. Only the structured seeds of the
// inverse kinematics: a candidate is one of many, and the random seeds cost most when the pose is
// out of reach.
std::optional<Joints> held_at(const Rig& rig, const Joints& from, const Pose& base_from_flange) {
  auto q = rig.planner.solve(base_from_flange, from, 0);
  if (q && !rig.planner.clear_of_table(*q)) q.reset();
  return q;
}

bool holds(const Rig& rig, const Joints& from, const Pose& base_from_flange) {
  return held_at(rig, from, base_from_flange).has_value();
}

}  // namespace

std::vector<ViewCandidate> reachable_candidates(const Rig& rig, const Joints& from,
                                                const std::vector<ViewCandidate>& candidates, double speed) {
  // Each candidate on its own thread of work (the inverse kinematics is the cost), kept in order.
  std::vector<std::optional<ViewCandidate>> reached(candidates.size());
  tbb::parallel_for(size_t(0), candidates.size(), [&](size_t k) {
    const ViewCandidate& c = candidates[k];
    if (c.poses.empty()) return;
    if (c.kind == ViewCandidate::Kind::Silhouette) {
      // The roll the arm reaches soonest from `from`: the same image turned, and a quarter turn
      // of the wrist can cost the arm a second or two each way (2.1 against 3.3 s there and back
      // for a view from 70 degrees).
      double quickest = 1e30;
      for (double roll : {0.0, 90.0, -90.0, 180.0}) {
        const Pose camera = rolled_about_optical_axis(c.poses.front(), roll);
        const auto q = held_at(rig, from, rig.flange_for_camera(rigid_inverse(camera)));
        if (!q) continue;
        const double seconds = joint_move_seconds(rig.planner.limits(), from, *q);
        if (seconds >= quickest) continue;
        quickest = seconds;
        ViewCandidate v = c;
        v.poses = {camera};
        reached[k] = std::move(v);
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

namespace {

// The moves a choice of extra views prices, planned once each: the greedy choice prices every
// candidate after those it has taken, so the same move from the same joints comes up again and
// again. A move is keyed by its start joints, target, kind and speed, exactly, so a remembered
// answer is the one the planner would give.
class PlannedMoves {
 public:
  explicit PlannedMoves(const MotionPlanner& planner) : planner_(planner) {}
  // The move's end joints and duration; throws the planner's MotionError for a refused move.
  std::pair<Joints, double> plan(const Joints& from, const Pose& target, MotionKind kind, const std::string& name,
                                 double speed) {
    Key key;
    std::copy(from.begin(), from.end(), key.begin());
    std::copy(target.data(), target.data() + 16, key.begin() + 6);
    key[22] = double(int(kind));
    key[23] = speed;
    if (auto it = known_.find(key); it != known_.end()) {
      if (!it->second) throw MotionError(name, "", "refused (planned before)");
      return *it->second;
    }
    try {
      const PlannedMotion m = planner_.plan(from, target, kind, name, speed);
      return *(known_[key] = std::pair{m.path.back(), m.duration});
    } catch (const MotionError&) {
      known_[key] = std::nullopt;
      throw;
    }
  }

 private:
  using Key = std::array<double, 24>;
  const MotionPlanner& planner_;
  std::map<Key, std::optional<std::pair<Joints, double>>> known_;
};

double added_motion_s(const Rig& rig, const Joints& from, const std::vector<ViewCandidate>& chosen, double speed,
                      const std::vector<std::vector<Pose>>& then, PlannedMoves& moves) {
  const Pose home = rig.planner.arm().forward(from);
  // The seconds of the move from q to w, or, where that move is refused (the wrist would pass the
  // table), through the rest pose instead (throws when even that move is refused); q ends at w.
  auto go = [&](Joints& q, const Waypoint6& w) {
    try {
      const auto [end, seconds] = moves.plan(q, w.base_from_flange, w.kind, w.name, w.speed_mm_s);
      q = end;
      return seconds;
    } catch (const MotionError&) {
      const double back = moves.plan(q, home, MotionKind::Joint, "back to rest", 0).second;
      const auto [end, seconds] = moves.plan(from, w.base_from_flange, w.kind, w.name, w.speed_mm_s);
      q = end;
      return back + seconds;
    }
  };
  // The quickest of the moves from q to one grasp's approaches (the pick takes the quicker jaw order).
  auto quickest = [&](const Joints& q, const std::vector<Pose>& approaches, bool through_rest) {
    double best = std::numeric_limits<double>::infinity();
    for (const Pose& p : approaches) try {
        Joints at = q;
        const Waypoint6 w{"on to the approach", p, MotionKind::Joint};
        best = std::min(best, through_rest ? go(at, w) : moves.plan(q, p, MotionKind::Joint, w.name, 0).second);
      } catch (const MotionError&) {
      }
    return best;
  };
  // The time from `from` straight to the best grasp's approach, which the extras replace (none, or
  // refused: price them as ending back at rest).
  const double direct = then.empty() ? std::numeric_limits<double>::infinity() : quickest(from, then.front(), false);
  Joints q = from;
  double seconds = 0;
  for (const Waypoint6& w : extra_view_moves(rig, chosen, speed)) seconds += go(q, w);
  // A view's exposure, and a sweep's last frame, which may run past the end of its line.
  seconds += double(chosen.size()) * rig.camera.frame_period_s();
  if (!std::isfinite(direct)) return seconds + go(q, {"back to rest", home, MotionKind::Joint});
  // The re-plan after the extras may rank another grasp first: the slowest onward move of those.
  double onward = -std::numeric_limits<double>::infinity();
  for (const std::vector<Pose>& approaches : then)
    if (const double t = quickest(q, approaches, true); std::isfinite(t)) onward = std::max(onward, t);
  if (!std::isfinite(onward))
    throw MotionError("on to the approach", "after the extra views", "no approach plans from there, even through rest");
  return seconds + onward - direct;
}

}  // namespace

double extra_views_motion_s(const Rig& rig, const Joints& from, const std::vector<ViewCandidate>& chosen,
                            double speed, const std::vector<std::vector<Pose>>& then) {
  PlannedMoves moves(rig.planner);
  return added_motion_s(rig, from, chosen, speed, then, moves);
}

namespace {

// The model's footprint radius about `centre`, plus the plan's laser margin: how far either side
// of the centre a turned sweep must run to cross everything the views kept.
double sweep_half_span(const TriangleMesh& model, const Eigen::Vector3d& centre, const AcquisitionPlan& plan) {
  double r = 0;
  for (const Eigen::Vector3d& v : model.vertices) r = std::max(r, (v - centre).head<2>().norm());
  return std::min(r + plan.laser_margin, plan.workspace_size / 2);
}

}  // namespace

ExtraViewChoice choose_extra_views(const Rig& rig, const Joints& from, const AcquisitionPlan& plan,
                                   const Capture& capture, const ModelResult& model, const PlanResult& grasps,
                                   const Gripper& gripper, double speed, const ExtraViewSettings& s) {
  ExtraViewChoice out;
  GraspFocus focus;
  for (size_t i = 0; i < grasps.grasps.size() && int(i) < s.weighted_grasps; ++i)
    for (const Contact& k : grasps.grasps[i].contacts) focus.contacts.push_back(k.point);
  if (!grasps.grasps.empty()) {
    const Facets facets = facet_geometry(model.mesh);
    for (int side = 0; side < 2; ++side)
      focus.pads.push_back(pad_facets(facets, grasps.grasps.front(), gripper, side));
  }
  EvidenceSettings es;
  es.beam_size = model.beams.beam_size;
  const SurfaceEvidence evidence = surface_evidence(model.mesh, capture, model.silhouettes, model.laser, es);

  const Eigen::Vector3d centre = 0.5 * (capture.workspace.min + capture.workspace.max);
  std::vector<ViewCandidate> all = candidate_views(plan, centre, sweep_half_span(model.mesh, centre, plan), s.space);
  // Short sweeps over each pad of the best grasp, lit from its side.
  if (!grasps.grasps.empty() && capture.laser && capture.laser->origin_in_camera)
    for (int side = 0; side < 2; ++side) {
      const Contact& k = grasps.grasps.front().contacts[size_t(side)];
      for (ViewCandidate& v : pad_sweeps(plan, k.point, k.patch_normal, *capture.laser->origin_in_camera,
                                         0.5 * gripper.jaw_width + s.pad_sweep_margin_mm,
                                         "pad " + std::to_string(side), s.space))
        all.push_back(std::move(v));
    }
  out.candidates = all.size();
  out.reachable = reachable_candidates(rig, from, all, speed);
  auto ordered = [&](const std::vector<size_t>& picks) {
    std::vector<ViewCandidate> views;
    for (size_t k : picks) views.push_back(out.reachable[k]);
    return in_motion_order(std::move(views), centre);
  };
  // Priced as what they add before the pick: the arm goes on to the approach of one of the best
  // grasps (the cycle's waypoints are the default plan settings'), or back to rest without a grasp.
  std::vector<std::vector<Pose>> approach;
  for (size_t i = 0; i < grasps.grasps.size() && int(i) < s.weighted_grasps; ++i)
    approach.push_back(approach_flanges(rig, grasps.grasps[i], gripper, PlanSettings{}));
  PlannedMoves moves(rig.planner);
  const MotionSeconds seconds = [&](const std::vector<size_t>& picks) {
    return added_motion_s(rig, from, ordered(picks), speed, approach, moves);
  };
  NextViewSettings choice = s.choice;
  choice.evidence = es;
  out.plan = choose_next_views(model.mesh, evidence, capture, model.silhouettes, focus, out.reachable, choice, seconds);
  std::vector<size_t> picks;
  for (const ChosenView& v : out.plan.chosen) picks.push_back(v.candidate);
  out.chosen = ordered(picks);
  return out;
}

void take_extra_views(Rig& rig, const std::vector<ViewCandidate>& chosen, double speed, CycleLog& log,
                      Acquisition& out, const std::function<cv::Mat()>& true_mask) {
  StageTimer timer(log, "extra views", &rig.robot);
  const Joints rest = rig.robot.state().joints;
  const Pose rest_flange = rig.planner.arm().forward(rest);
  Capture& c = out.capture;
  // A move, or, when it is refused from here, the same move from the rest pose.
  auto go = [&](const Waypoint6& w, bool wait = true) {
    try {
      check_moves(rig, rig.robot.state().joints, {w});
    } catch (const MotionError&) {
      rig.robot.move(rest_flange, MotionKind::Joint, "back to where the extra views began");
    }
    rig.robot.move(w.base_from_flange, w.kind, w.name, w.speed_mm_s, wait);
  };
  for (const ViewCandidate& v : chosen) {
    if (v.poses.empty()) continue;
    if (v.kind == ViewCandidate::Kind::Silhouette) {
      go({v.name, rig.flange_for_camera(rigid_inverse(v.poses.front())), MotionKind::Joint});
      const Frame f = rig.camera.grab();
      View view;
      view.image = f.image;
      view.camera_from_world = rig.camera_from_world(rig.robot.flange_at(f.time_s));
      if (true_mask) out.true_masks.push_back(true_mask());
      c.views.push_back(std::move(view));
      log.event("extra " + v.name);
      continue;
    }
    if (!c.laser) continue;
    const std::vector<Waypoint6> sweep = sweep_moves(rig, v, speed);
    go(sweep[0]);
    rig.laser.set(true);
    size_t frames = 0;
    try {
      go(sweep[1], false);
      do {
        const Frame f = rig.camera.grab();
        View frame;
        frame.image = f.image;
        frame.camera_from_world = rig.camera_from_world(rig.robot.flange_at(f.time_s));
        c.laser->frames.push_back(std::move(frame));
        ++frames;
      } while (rig.robot.state().moving);
    } catch (...) {
      rig.laser.set(false);
      throw;
    }
    rig.laser.set(false);
    log.event("extra " + v.name + ": " + std::to_string(frames) + " frames");
  }
  timer.done();
}

}  // namespace beamgrasp::robot
