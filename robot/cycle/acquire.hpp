// The acquisition sequence of II.C, II.D and II.F, written once against the Rig interfaces:
// overview and centering, the nine silhouette views (re-centred when the top view's silhouette
// touches the image border), and the laser sweep as one straight-line move with frames grabbed
// while the arm moves. Each stage's waypoints are planned and checked before its first motion, and
// the laser sweep (for the centre the overview found) is checked before the views move too, so an
// unreachable sweep stops the cycle after the overview alone.
#pragma once

#include "engine/core/capture.hpp"
#include "robot/acquisition_plan.hpp"
#include "robot/cycle/log.hpp"
#include "robot/interfaces.hpp"
#include "robot/motion.hpp"

namespace beamgrasp::robot {

struct AcquireSettings {
  AcquisitionPlan plan;
  double sweep_speed_mm_s = 0;   // 0: plan.laser_spacing per camera frame
  int max_recentre = 2;          // re-centerings allowed when the top view touches the border
  // A circle view the arm cannot reach at any roll is taken from nearer and higher instead: the
  // range down in tenths to the paper's 300 mm, the elevation up in 5-degree steps to 85, the
  // first that plans (for a wide scene's views, drawn back to the arm's reach; the view then sees
  // less of the cube, which a capture with outside_image Keep allows). Off: the cycle stops there.
  bool nearer_views = false;
};

struct Acquisition {
  Capture capture;               // images decoded in memory, poses from the controller's reports
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int recentred = 0;
  std::vector<cv::Mat> true_masks;  // simulation only (filled by the caller's camera), else empty
};

// `true_mask`, when given, is asked for the ground-truth mask of the frame just grabbed (the
// simulated camera has one); leave it empty on a real rig. Fills `out` as it goes, so when a
// motion fails (it throws) what was acquired so far is still there.
void acquire(Rig& rig, const AcquireSettings& settings, CycleLog& log, Acquisition& out,
             const std::function<cv::Mat()>& true_mask = {});

// Plans every move of `targets` in order from the robot's joints now (full dense checks) without
// moving; throws MotionError naming the first that cannot be made. Returns the motion seconds.
struct Waypoint6 {
  std::string name;
  Pose base_from_flange;
  MotionKind kind;
  double speed_mm_s = 0;
  double jaw_opening = 0;  // mm the fingers stand apart during the move (0: fully open)
};
double check_moves(const Rig& rig, const Joints& start, const std::vector<Waypoint6>& targets);
double check_moves(const MotionPlanner& planner, const Joints& start, const std::vector<Waypoint6>& targets);

// The planning half of the acquisition, which moves nothing: shared by acquire() and the
// acquisition plan that `beamgrasp views` writes for any arm (robot/cycle/views_plan.hpp).
// The first roll of the camera about its optical axis (a silhouette does not care about it) whose
// joint move from q plans; updates q. nullopt, with *why, when none does.
std::optional<Waypoint6> reachable_roll(const MotionPlanner& planner, const Calibration& cal, Joints& q,
                                        const Pose& camera_from_world, const std::string& name, std::string* why);
// The sweep's two waypoints over x_lo .. x_hi at the centre's y: along +x, else along -x (the other
// start puts the wrist elsewhere, and a line that meets a joint limit one way may clear it the
// other; the frames carry their own poses either way). Where neither plans over the whole span (an
// end beyond the arm's reach), x_lo or x_hi moves in until one does, by at most half the span.
// Throws MotionError when none plans.
std::vector<Waypoint6> plan_sweep(const MotionPlanner& planner, const Calibration& cal, const Joints& from,
                                  const AcquisitionPlan& plan, const Eigen::Vector3d& centre, double& x_lo, double& x_hi,
                                  double speed, CycleLog* log);
// The sweep's extent for this centre: the edges the images found, within the workspace.
void sweep_span(const AcquisitionPlan& plan, const Eigen::Vector3d& centre, double found_lo, double found_hi,
                double& lo, double& hi);

}  // namespace beamgrasp::robot
