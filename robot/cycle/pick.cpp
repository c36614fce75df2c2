#include "robot/cycle/pick.hpp"

#include <cmath>
#include <limits>

#include "robot/cycle/acquire.hpp"
#include "robot/motion.hpp"
#include "robot/serial/robot_error.hpp"

namespace beamgrasp::robot {

namespace {

std::string mm(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f mm", v);
  return b;
}

}  // namespace

std::vector<Pose> approach_flanges(const Rig& rig, const Grasp& g, const Gripper& gripper, const PlanSettings& plan) {
  std::vector<Pose> out;
  Grasp twin = g;
  for (int order = 0; order < 2; ++order) {
    out.push_back(rig.flange_for_tool(grasp_waypoints(twin, gripper, plan).front().world_from_tool));
    twin.world_from_tool = jaw_flipped(twin.world_from_tool);
  }
  return out;
}

double pick_width_tolerance(const PickSettings& s, double beam_size_mm) {
  return std::max(s.width_tolerance_mm, 1.5 * beam_size_mm);
}

WidthInterval pick_width_interval(const Grasp& g, const PickSettings& s) {
  return {g.width - s.width_tolerance_mm - g.inward_excess[0] - g.inward_excess[1],
          g.width + s.width_tolerance_mm + s.wider_allowance_mm};
}

namespace {

// The moves of one grasp in the jaw order whose path plans and whose approach is the quicker
// (joint 6 may turn half a circle less; the first order on a tie): both give the same grasp. Empty
// when neither plans (`why` says what refused the last).
struct GraspMoves {
  std::vector<Waypoint6> moves;      // approach, grasp, lift
  std::optional<Waypoint6> detour;   // back to rest first
  bool flipped = false;
};
GraspMoves plan_grasp_moves(Rig& rig, const Grasp& g, const Gripper& gripper, const PlanSettings& plan,
                            const PickSettings& s, const std::optional<Joints>& rest, std::string& why) {
  GraspMoves best;
  double quickest = std::numeric_limits<double>::infinity();
  const Joints here = rig.robot.state().joints;
  const double opening = opening_on_approach(g, gripper);
  for (bool flip : {false, true}) {
    Grasp twin = g;
    if (flip) twin.world_from_tool = jaw_flipped(g.world_from_tool);
    std::vector<Waypoint6> candidate;
    for (const Waypoint& w : grasp_waypoints(twin, gripper, plan)) {
      const MotionKind kind = w.name == "approach" ? MotionKind::Joint : MotionKind::Straight;
      const double speed = w.name == "grasp" ? s.approach_speed_mm_s : s.lift_speed_mm_s;
      // The fingers as the jaws stand on the way in (the lift checked as if still open so far).
      candidate.push_back({w.name, rig.flange_for_tool(w.world_from_tool), kind, kind == MotionKind::Joint ? 0 : speed,
                           opening});
    }
    std::optional<Waypoint6> via_rest;
    double seconds = 0;
    // Retreat: back up along the approach if the grip is refused (same pose as approach).
    try {
      check_moves(rig, here, candidate);
      seconds = rig.planner.plan(here, candidate[0].base_from_flange, MotionKind::Joint, "approach", 0, opening).duration;
    } catch (const MotionError& e) {
      why = e.what();
      if (!rest) continue;
      // Through the rest pose: back there first, then the same moves.
      std::vector<Waypoint6> via = candidate;
      via.insert(via.begin(), {"back to rest before the approach", rig.planner.arm().forward(*rest), MotionKind::Joint});
      try {
        check_moves(rig, here, via);
        seconds = rig.planner.plan(here, via[0].base_from_flange, MotionKind::Joint, via[0].name).duration +
                  rig.planner.plan(*rest, candidate[0].base_from_flange, MotionKind::Joint, "approach", 0, opening).duration;
      } catch (const MotionError&) {
        continue;
      }
      via_rest = via.front();
    }
    if (seconds >= quickest) continue;
    quickest = seconds;
    best.moves = candidate;
    best.detour = via_rest;
    best.flipped = flip;
  }
  return best;
}

// Open, approach, close where the jaws stall, judge the width, lift, judge the slip. Returns
// whether it held; `attempt` says what happened.
bool try_grasp(Rig& rig, const Grasp& g, const Gripper& gripper, const GraspMoves& m, const PickSettings& s,
               size_t rank, CycleLog& log, PickAttempt& attempt) {
  const double opening = opening_on_approach(g, gripper);
  if (m.detour) {
    log.event("grasp " + std::to_string(rank) + ": the approach is refused from here; going through rest");
    rig.robot.move(m.detour->base_from_flange, m.detour->kind, m.detour->name);
  }
  rig.robot.open_gripper(opening);
  rig.robot.move(m.moves[0].base_from_flange, m.moves[0].kind, "approach");
  rig.robot.move(m.moves[1].base_from_flange, m.moves[1].kind, "grasp", m.moves[1].speed_mm_s);
  const double target = std::max(0.0, g.width - s.close_beyond_mm);
  attempt.measured_width = rig.robot.close_gripper(target);
  const bool closed_fully = attempt.measured_width <= target + 0.05;
  const WidthInterval accepted = pick_width_interval(g, s);
  attempt.width_low = accepted.low;
  attempt.width_high = accepted.high;
  if (closed_fully || !accepted.contains(attempt.measured_width)) {
    attempt.outcome = closed_fully ? "nothing between the jaws (closed to " + mm(attempt.measured_width) + ")"
                                   : "jaws stopped at " + mm(attempt.measured_width) + ", planned " + mm(g.width) +
                                         " (" + mm(accepted.low) + " to " + mm(accepted.high) +
                                         "): not the planned surfaces";
    log.event("grasp " + std::to_string(rank) + ": " + attempt.outcome + "; backing off");
    rig.robot.open_gripper(opening);
    rig.robot.move(m.moves[0].base_from_flange, MotionKind::Straight, "retreat", s.lift_speed_mm_s);
    return false;
  }
  rig.robot.move(m.moves[2].base_from_flange, m.moves[2].kind, "lift", m.moves[2].speed_mm_s);
  // The width after the lift says whether the object slipped out.
  const double after = rig.robot.state().gripper_width;
  if (std::abs(after - attempt.measured_width) > s.slip_width_mm) {
    attempt.outcome = "the object slipped during the lift";
    return false;
  }
  attempt.outcome = "held";
  return true;
}

}  // namespace

PickResult pick(Rig& rig, const std::vector<Grasp>& ranked, const Gripper& gripper, const PlanSettings& plan,
                const PickSettings& s, CycleLog& log, const std::optional<Joints>& rest) {
  PickResult result;
  if (ranked.empty()) {
    result.reason = "no grasp was planned";
    return result;
  }
  for (size_t rank = 0; rank < ranked.size(); ++rank) {
    const Grasp& g = ranked[rank];
    PickAttempt attempt;
    attempt.rank = int(rank);
    attempt.planned_width = g.width;
    std::string why;
    const GraspMoves moves = plan_grasp_moves(rig, g, gripper, plan, s, rest, why);
    attempt.flipped = moves.flipped;
    if (moves.moves.empty()) {
      attempt.outcome = "unreachable: " + why;
      log.event("grasp " + std::to_string(rank) + " unreachable, trying the next");
      result.attempts.push_back(attempt);
      continue;
    }
    const bool held = try_grasp(rig, g, gripper, moves, s, rank, log, attempt);
    result.attempts.push_back(attempt);
    if (!held) continue;
    result.held = true;
    result.rank = int(rank);
    result.world_from_tool = attempt.flipped ? jaw_flipped(g.world_from_tool) : g.world_from_tool;
    log.event("grasp " + std::to_string(rank) + " held at " + mm(attempt.measured_width) + " (planned " + mm(g.width) + ")");
    return result;
  }
  result.reason = "no ranked grasp held: " + result.attempts.back().outcome;
  return result;
}

}  // namespace beamgrasp::robot
