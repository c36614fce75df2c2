// The rig's calibration: one file that ties camera, laser, gripper and table to the robot's base.
// Written by `beamgrasp calibrate`, read by `beamgrasp run` and `beamgrasp capture`.
#pragma once

#include <filesystem>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/core/camera.hpp"
#include "engine/core/pose.hpp"

namespace beamgrasp::robot {

struct Calibration {
  CameraModel camera;                           // intrinsics and distortion
  Pose robot_from_world = Pose::Identity();     // the table frame in the robot's base
  Pose flange_from_camera = Pose::Identity();   // hand-eye (Tsai)
  Pose flange_from_tool = Pose::Identity();     // jaw tip centre, from the gripper's drawing (URDF)
  Eigen::Vector4d laser_plane_in_camera{0, 0, 1, 0};  // n, d with |n| = 1
  Eigen::Vector3d laser_origin_in_camera = Eigen::Vector3d::Zero();
  // How well it fitted (reported, not used).
  double reprojection_px = 0;
  double laser_plane_rms_mm = 0;
  // The table plane's error: RMS height, over the board images, of the board's corners (each
  // image's own PnP pose carried through the arm and the hand-eye) above the fitted table. The
  // planner keeps the fingers this much further above it (PlanSettings::table_error_mm).
  double table_plane_rms_mm = 0;
  int images = 0;
};

// The printed board. The world frame is defined by it: its first inner corner lies at
// first_corner (world x, y) with rows along world +x and columns along world -y (OpenCV's board
// frame, z into the table).
struct BoardSpec {
  int cols = 10, rows = 7;         // inner corners (cols + rows odd: the corner order is unambiguous)
  double square = 11.0;            // mm
  Eigen::Vector2d first_corner{-49.5, 33.0};
  Pose world_from_board() const;
};

// calibration/1 JSON. Throws InputError naming the file and key.
Calibration read_calibration(const std::filesystem::path& file);
// The same checks on a parsed document; `file` names it in every message.
Calibration calibration_from_json(const nlohmann::json& j, const std::filesystem::path& file);
void write_calibration(const std::filesystem::path& file, const Calibration& c);  // atomic

}  // namespace beamgrasp::robot
