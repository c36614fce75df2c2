// The fits calibrate_rig makes (robot/cycle/calibrate_rig.hpp), apart from the sequence that
// takes the board views: a mean pose, a robust plane, and the joint refinement of the camera, the
// camera-to-wrist pose and the board over every corner with the camera tied to the arm's poses.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/core/camera.hpp"
#include "engine/core/pose.hpp"

namespace beamgrasp::robot {

// The mean translation and the rotation nearest the mean rotation matrix.
Pose average_pose(const std::vector<Pose>& poses);

struct PlaneFit {
  Eigen::Vector4d plane{0, 0, 1, 0};  // n, d with |n| = 1
  int inliers = 0;
  double rms = 0;                     // mm, of the inliers
};
// The least-squares plane through the points (the smallest eigenvector of their scatter).
Eigen::Vector4d least_squares_plane(const std::vector<Eigen::Vector3d>& pts);
// RANSAC (seeded) for the inliers within inlier_mm, then least squares on them.
PlaneFit robust_plane(const std::vector<Eigen::Vector3d>& pts, double inlier_mm, unsigned seed);

// A small rigid motion from a 6-vector (rotation vector, translation).
Pose exp_pose(const Eigen::Matrix<double, 6, 1>& x);

// Joint refinement over every corner of every image: the intrinsics, flange_from_camera and
// robot_from_board, with each image's camera pose tied to the robot's reported flange pose instead
// of being free (calibrateCamera's six unknowns an image). Levenberg-Marquardt, numeric Jacobian.
struct JointModel {
  CameraModel camera;
  Pose flange_from_camera, robot_from_board;
};
JointModel refine_jointly(const JointModel& start, const std::vector<Pose>& base_from_flange,
                          const std::vector<std::vector<cv::Point3f>>& object_points,
                          const std::vector<std::vector<cv::Point2f>>& image_points, double* rms_px);
// Reprojection RMS of each image under a joint model (camera poses tied to the arm's).
std::vector<double> per_image_rms(const JointModel& m, const std::vector<Pose>& base_from_flange,
                                  const std::vector<std::vector<cv::Point3f>>& object_points,
                                  const std::vector<std::vector<cv::Point2f>>& image_points);

double median_of(std::vector<double> v);

}  // namespace beamgrasp::robot
