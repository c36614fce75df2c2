// run.json (format "run/1"): what `beamgrasp run` did, from the options it ran with to the pick's
// attempts and, in simulation, what the truth says. Plain data, so that any layer above io can
// fill it (robot/runs/run_folder.hpp does, from a RunOutcome) and any tool can read the file.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace beamgrasp::io {

struct RunReport {
  // What was asked.
  std::string robot, object, pose;
  unsigned seed = 0;
  struct Errors {
    double pose_mm = 0, pose_deg = 0, hand_eye_mm = 0, hand_eye_deg = 0, laser_timing_ms = 0;
    unsigned seed = 0;
  } errors;                                  // the simulated arm's errors
  struct Calibration {
    std::string source;                      // the file loaded, or "calibrated"
    double reprojection_px = 0, laser_plane_rms_mm = 0;
    int images = 0;
  } calibration;
  // What it took.
  struct Stage {
    std::string name;
    double wall_ms = 0, motion_s = 0;
  };
  std::vector<Stage> stages;
  double motion_s = 0;                       // the robot's time over the whole run
  std::vector<std::string> events;
  // How it ended.
  std::string error;                         // what stopped the cycle (empty: it ran to its end)
  std::optional<bool> stop_confirmed;        // after an error
  std::string failure_stage, failure_reason;
  struct Attempt {
    int rank = 0;
    bool jaws_flipped = false;
    std::string outcome;
    double planned_width = 0, measured_width = 0;
    double width_low = 0, width_high = 0;  // the jaw stops the pick accepted
  };
  struct Pick {
    bool held = false;
    int rank = -1;
    std::string reason;
    std::vector<Attempt> attempts;
    std::optional<bool> truth_pad_rays, truth_physics;  // simulation
    std::string physics_detail;
  } pick;
  struct Model {
    size_t triangles = 0;
    double combined_iou = 0, missed_fraction = 0, top_rms_mm = 0;
  };
  std::optional<Model> model;                // where the true object is known
  // With --register-views on (engine/model/view_registration.hpp): what the views' agreement gave.
  struct Registration {
    bool accepted = false;
    double common_x_mm = 0, common_y_mm = 0;  // camera frame, every view and laser frame
    double largest_own_mm = 0;                // the largest view's own shift beyond it
    double incoherence_before_px = 0, incoherence_after_px = 0;
    double volume_before_mm3 = 0, volume_after_mm3 = 0;
    double ms = 0;
  };
  std::optional<Registration> registration;
};

// "held", "not held", "stopped" (after an error, the stop confirmed) or "stop not confirmed".
std::string run_status(const RunReport& r);
nlohmann::json run_report_json(const RunReport& r);
// Writes run.json atomically. Controller text is escaped where it enters the events; any byte that
// is still not UTF-8 is replaced.
void write_run_report(const std::filesystem::path& file, const RunReport& r);

}  // namespace beamgrasp::io
