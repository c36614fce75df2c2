// `beamgrasp eval`'s report: one record per simulated cycle, and the summary a user reads (success
// rate with its Wilson 95% interval per object, pose and error level; failures by stage and
// reason; cycle and host times), as Markdown (the plot is app/success_plot.hpp).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace beamgrasp::app {

struct EvalRecord {
  std::string object, pose;
  unsigned seed = 0;
  double level = 0;
  bool success = false;
  std::string failure_stage, failure_reason;
  double iou = -1, top_rms_mm = -1, missed_fraction = -1;  // -1: no model
  double planned_width = 0, true_width = 0;
  double gravity_lever_mm = -1;                   // of the grasp that held, else the best (-1: no grasp)
  double width_error_mm = 3.0;                    // the model's stated width error: the pick's tolerance
  double wider_allowance_mm = 4.5;                // what the pick allows more on the wide side
  // The last grasp the jaws closed on (held or not): the jaw stops the pick accepted, and whether
  // the part's true width along its closing line lies among them (-1: the jaws never closed).
  double width_low = -1, width_high = -1, closed_true_width = -1;
  int width_in_interval = -1;
  double lowest_finger_mm = 0;                    // the open fingers' lowest corner above the table then
  double motion_s = 0, host_ms = 0;
  int attempts = 0;
  int truth_geometric = -1, truth_physics = -1;  // -1 unknown, 0 no, 1 yes
  // Do the patches follow the true faces (eval/face_coverage.hpp)? Of the faces a pad can rest on
  // that some view saw: how many, how many one patch covers for at least 80% of their seen area,
  // and the lowest share. faces = -1: no plan.
  int faces = -1, faces_covered = 0;
  double lowest_face_coverage = -1;
  // The laser-observed share of the surface under each pad of the grasp the pick used (or the best
  // planned), the smaller of the two (engine/observe/surface_evidence.hpp); -1: no grasp.
  double pad_laser_min = -1;
  std::map<std::string, double> stage_ms;         // host time per stage
  std::map<std::string, double> stage_robot_s;    // the robot's time per stage (motion, gripper, exposures)
  // With --views auto: the extra views and sweeps taken, and the arm time the choice priced them
  // at (what they add to the cycle; the stages' robot times say what they took). -1: fixed views.
  int extra_views = -1;
  double extra_priced_s = -1;
  // With --register-views on: whether the views' shifts were kept, and their incoherence (px) as
  // given and as found (engine/model/view_registration.hpp). registered = -1: off.
  int registered = -1;
  double incoherence_before_px = -1, incoherence_after_px = -1;
  nlohmann::json to_json() const;
};

// Wilson score interval for k successes in n trials at 95% (z = 1.96); {0, 1} for n = 0.
std::pair<double, double> wilson_interval(int k, int n, double z = 1.96);

// The summary as Markdown (also printed): the table by object, pose and level, the totals by
// level, the failures by stage and reason, cycle time median and p95, host time per stage.
std::string summary_markdown(const std::vector<EvalRecord>& records, const std::string& command);

double overall_success(const std::vector<EvalRecord>& records);

}  // namespace beamgrasp::app
