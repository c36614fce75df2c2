// Calibration (II.B), written against the Rig interfaces: the arm shows the camera a checkerboard
// lying on the table from a spread of poses, grabbing each pose once with the laser off (the
// board) and once with it on (the line on the board). Then OpenCV's calibrateCamera gives the
// intrinsics, calibrateHandEye with Tsai's method the camera-to-wrist pose, the board's pose the
// table frame in the robot's base, and a robust plane fit through the triangulated line points the
// laser's light plane.
#pragma once

#include <vector>

#include "base/error.hpp"
#include "robot/rig_calibration.hpp"
#include "robot/cycle/log.hpp"
#include "robot/interfaces.hpp"

namespace beamgrasp::robot {

struct CalibrationPlan {
  int poses = 30;
  double range_min = 300.0, range_max = 370.0;  // mm from the camera to the board centre
  double elevation_min_deg = 50.0;              // of the viewing direction above the table
  double roll_deg = 25.0;                       // +- about the optical axis
  unsigned seed = 1;                            // RANSAC of the laser plane
  double plane_inlier_mm = 0.25;
  // The gate: a solution outside these is never returned. It is retried with other poses up to
  // `retries` times, then refused with CalibrationError.
  int min_boards = 12;
  double max_reprojection_px = 0.5;
  double max_hand_eye_mm = 1.0, max_hand_eye_deg = 0.2;  // RMS spread of the board's pose in the base
  double outlier_image_px = 1.0;  // an image this far off (and 4x the median) is dropped
  int retries = 2;
};

struct CalibrationOutcome {
  Calibration calibration;
  int poses_tried = 0, boards_found = 0, attempts = 0;
  double hand_eye_residual_mm = 0, hand_eye_residual_deg = 0;
  int laser_points = 0, laser_inliers = 0;
  std::vector<Pose> camera_from_board, base_from_flange;  // per board image, for diagnostics
  std::vector<std::vector<Eigen::Vector2d>> corners;     // detected, board order
};

// A calibration that failed its gate (too few boards, reprojection or hand-eye residual over the
// limit) after every retry: the cycle must not go on with it (exit 3, the message says why).
class CalibrationError : public PipelineError {
 public:
  using PipelineError::PipelineError;
};

// `nominal`: the drawings' values (URDF frames, the lens's nominal intrinsics, where the board was
// laid), used only to aim the camera. `flange_from_laser`: the laser's mounting from the URDF,
// for the light's origin (a plane fit cannot give it).
CalibrationOutcome calibrate(Rig& rig, const BoardSpec& board, const CalibrationPlan& plan,
                             const Pose& flange_from_laser, CycleLog& log);

}  // namespace beamgrasp::robot
