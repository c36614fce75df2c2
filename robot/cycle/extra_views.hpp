// The arm's side of next-best views (issue 14): which candidates the arm can take, and the moves
// that take them.
#pragma once

#include <vector>

#include "engine/next_views.hpp"
#include "robot/cycle/acquire.hpp"

namespace beamgrasp::robot {

// The candidates the arm reaches: a view at the first roll about its optical axis at which the arm
// holds the camera within its joint limits (inverse kinematics on the branch nearest `from`) with
// everything on the flange clear of the table (its pose takes that roll); a sweep when both ends
// are held so and its straight line plans in full (robot/motion.hpp) from its first frame, either
// way along the line (the frames then run in the order flown). The joint moves between them are
// planned in full by extra_views_motion_s.
std::vector<ViewCandidate> reachable_candidates(const Rig& rig, const Joints& from,
                                                const std::vector<ViewCandidate>& candidates, double sweep_speed_mm_s);

// The moves that take `chosen` in order: a joint move to each view; a joint move to each sweep's
// first frame and a straight line to its last at sweep_speed_mm_s.
std::vector<Waypoint6> extra_view_moves(const Rig& rig, const std::vector<ViewCandidate>& chosen,
                                        double sweep_speed_mm_s);

// `chosen` in the order the arm takes them: around the object by the azimuth of each camera (a
// sweep's middle frame) about `centre`, so that the base turns one way once.
std::vector<ViewCandidate> in_motion_order(std::vector<ViewCandidate> chosen, const Eigen::Vector3d& centre);

// The arm's seconds to take `chosen` in order from `from` and return there: each move planned
// from where the last ended, or, where that move is refused (the wrist would pass the table),
// through `from` again.
double extra_views_motion_s(const Rig& rig, const Joints& from, const std::vector<ViewCandidate>& chosen,
                            double sweep_speed_mm_s);

}  // namespace beamgrasp::robot
