// The arm's side of next-best views: which candidates the arm can take, and the moves
// that take them.
#pragma once

#include <optional>
#include <vector>

#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/observe/next_views.hpp"
#include "robot/cycle/acquire.hpp"
#include "robot/view_candidates.hpp"

namespace beamgrasp::robot {

// The candidates the arm reaches: a view at the roll about its optical axis (0, 90, -90, 180) at
// which the arm holds the camera within its joint limits (inverse kinematics on the branch nearest
// `from`) with everything on the flange clear of the table, the one it reaches soonest from `from`
// where several do (its pose takes that roll); a sweep when both ends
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

// The arm's seconds that taking `chosen` in order from `from` adds: each move planned from where
// the last ended, or, where that move is refused (the wrist would pass the table), through `from`
// again, and a camera frame period each (a view's exposure; a sweep's last frame, which may run
// past the end of its line). Without `then`, the extras end back at `from`: their whole time.
// With `then` (for each grasp the pick may take next, the best first, its approach's flange pose
// in either jaw order, of which the pick takes the quicker), they end at the slowest of those
// grasps' approaches (the re-plan may rank another first), less the move from `from` straight to
// the best one's: what they add to the cycle at most.
double extra_views_motion_s(const Rig& rig, const Joints& from, const std::vector<ViewCandidate>& chosen,
                            double sweep_speed_mm_s, const std::vector<std::vector<Pose>>& then = {});

struct ExtraViewSettings {
  NextViewSettings choice;
  CandidateSpace space;
  // The best this many grasps' contacts weigh more, and their approaches price the extras.
  int weighted_grasps = 3;
  double pad_sweep_margin_mm = 3.0;  // a pad's own sweeps run this far past the jaw's half width
  // The plan after the extra views ranks by PlanSettings::observed_weight: 2 (a pair both of whose
  // patches the laser observed counts 3 times its area). On 10 cycles (5 objects, flat and tilted,
  // level 1) it held as many as 0 did, and put both pads on observed surface in 2 runs instead of 1.
  double observed_weight = 2.0;
};

struct ExtraViewChoice {
  size_t candidates = 0;                 // in the candidate space
  std::vector<ViewCandidate> reachable;  // as reached (a view's roll, a sweep's direction); the
                                         // plan's indices are into these
  NextViewPlan plan;
  std::vector<ViewCandidate> chosen;     // the plan's choice in the order the arm takes them
};

// After the fixed plan: the candidates around the capture's workspace centre that the arm reaches
// from `from`, and the next-best of them (engine/observe/next_views.hpp) for the model built from
// `capture` and its grasps, priced by extra_views_motion_s.
// `gripper` is the one the grasps were planned for (their pads' facets).
ExtraViewChoice choose_extra_views(const Rig& rig, const Joints& from, const AcquisitionPlan& plan,
                                   const Capture& capture, const ModelResult& model, const PlanResult& grasps,
                                   const Gripper& gripper, double sweep_speed_mm_s, const ExtraViewSettings& settings);

// Flies `chosen` (in order) and adds what it sees to out.capture: each view as an ordinary view
// (and its true mask when true_mask is given), each sweep's frames (laser on, grabbed while the
// arm moves) to the capture's laser frames. A move refused from where the last ended is made
// through `rest` (the joints the stage began at). Throws MotionError as the robot does.
void take_extra_views(Rig& rig, const std::vector<ViewCandidate>& chosen, double sweep_speed_mm_s, CycleLog& log,
                      Acquisition& out, const std::function<cv::Mat()>& true_mask = {});

}  // namespace beamgrasp::robot
