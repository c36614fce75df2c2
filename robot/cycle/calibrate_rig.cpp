#include "robot/cycle/calibrate_rig.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/camera.hpp"
#include "base/error.hpp"
#include "engine/laser/laser.hpp"
#include "robot/cycle/calibration_fits.hpp"
#include "robot/cycle/camera_roll.hpp"
#include "robot/motion.hpp"
#include "robot/serial/robot_error.hpp"

namespace beamgrasp::robot {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Pose from_cv(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Pose p = Pose::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) p(i, j) = r.at<double>(i, j);
    p(i, 3) = tvec.at<double>(i);
  }
  return p;
}

double grey_at(const cv::Mat& g, const cv::Point2f& p) {
  const int x = std::clamp(int(std::lround(p.x)), 0, g.cols - 1), y = std::clamp(int(std::lround(p.y)), 0, g.rows - 1);
  return g.at<uint8_t>(y, x);
}

// OpenCV may list the corners from either end, or mirrored. Put them in the board's own order:
// image handedness as seen from above (the board's z runs into the table, away from the camera)
// and the black square outside the first corner.
void canonical_order(std::vector<cv::Point2f>& c, int cols, int rows, const cv::Mat& grey) {
  auto at = [&](int i, int j) -> cv::Point2f& { return c[size_t(j) * cols + i]; };
  const cv::Point2f ex = at(1, 0) - at(0, 0), ey = at(0, 1) - at(0, 0);
  if (ex.x * ey.y - ex.y * ey.x < 0)
    for (int j = 0; j < rows; ++j) std::reverse(c.begin() + j * cols, c.begin() + (j + 1) * cols);
  const cv::Point2f c0 = at(0, 0), dx = at(1, 0) - c0, dy = at(0, 1) - c0;
  const double outside = grey_at(grey, c0 - 0.5f * dx - 0.5f * dy);  // square (0, 0): black
  const double beside = grey_at(grey, c0 + 0.5f * dx - 0.5f * dy);   // square (1, 0): white
  if (outside > beside) std::reverse(c.begin(), c.end());
}


}  // namespace

namespace {

// What one pass over the calibration poses collected: per board image, its corners, the arm's
// reported flange pose, and the frame with the laser on.
struct BoardViews {
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<Pose> base_from_flange;
  std::vector<cv::Mat> laser_frames;
  int tried = 0;
  void drop(size_t i) {
    object_points.erase(object_points.begin() + long(i));
    image_points.erase(image_points.begin() + long(i));
    base_from_flange.erase(base_from_flange.begin() + long(i));
    laser_frames.erase(laser_frames.begin() + long(i));
  }
  size_t size() const { return image_points.size(); }
};

// Stage 1: the board views. Poses spread over the reachable half-circle (the arm cannot look from
// behind its own base), over a band of elevations and ranges, rolled either way: Tsai's method
// needs rotations about several axes. `attempt` > 0 shifts the whole pattern (other azimuths,
// aims and rolls), for a retry that does not repeat the same images.
BoardViews collect_board_views(Rig& rig, const BoardSpec& board, const CalibrationPlan& plan, int attempt,
                               CycleLog& log) {
  BoardViews v;
  const Eigen::Vector3d centre(board.first_corner.x() + (board.cols - 1) * board.square / 2,
                               board.first_corner.y() - (board.rows - 1) * board.square / 2, 0.0);
  std::vector<cv::Point3f> board_pts;
  for (int j = 0; j < board.rows; ++j)
    for (int i = 0; i < board.cols; ++i) board_pts.emplace_back(float(i * board.square), float(j * board.square), 0.f);
  const double shift = attempt == 0 ? 0.0 : (attempt % 2 ? 0.5 : -0.5) * (1.0 + attempt / 2);  // of one pose step
  for (int k = 0; k < plan.poses; ++k) {
    const double f = plan.poses > 1 ? std::clamp((double(k) + shift) / (plan.poses - 1), 0.0, 1.0) : 0.5;
    const double az = (-100.0 + 200.0 * f) * kDeg;
    const double el = (plan.elevation_min_deg + (90.0 - plan.elevation_min_deg) * ((k * 7 + attempt) % 5) / 4.0) * kDeg;
    const double range = plan.range_min + (plan.range_max - plan.range_min) * ((k * 3 + attempt) % 4) / 3.0;
    const double roll = plan.roll_deg * (((k + attempt) % 3) - 1.0);
    // Aim off the board's centre too, so the board sweeps the whole image (the principal point and
    // the distortion are only pinned down by corners near the image's edges).
    const Eigen::Vector3d aim = centre + Eigen::Vector3d(15.0 * ((k % 3) - 1.0), 10.0 * (((k / 3 + attempt) % 3) - 1.0), 0.0);
    const Eigen::Vector3d eye = aim + range * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                                                std::sin(el));
    const Pose cam0 = look_at(eye, aim);
    const std::string name = "calibration pose " + std::to_string(k);
    ++v.tried;
    // The planned roll, else the nearest one the wrist reaches (the board looks the same rolled).
    std::string why;
    const auto reached = first_reachable_roll(
        cam0, roll, {0.0, 90.0, -90.0, 180.0},
        [&](const Pose& camera) { rig.robot.move(rig.flange_for_camera(rigid_inverse(camera)), MotionKind::Joint, name); },
        &why);
    if (!reached) {
      log.event(name + " skipped: " + why);
      continue;
    }
    const Frame board_frame = rig.camera.grab();
    const Pose reported = rig.robot.flange_at(board_frame.time_s);
    rig.laser.set(true);
    const Frame line_frame = rig.camera.grab();
    rig.laser.set(false);
    cv::Mat grey = board_frame.image;
    if (grey.channels() == 3) cv::cvtColor(grey, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCornersSB(grey, cv::Size(board.cols, board.rows), corners,
                                     cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_ACCURACY)) {
      log.event(name + ": no board found");
      continue;
    }
    // Sub-pixel refinement on the image gradient (the saddle point of each corner).
    cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-4));
    canonical_order(corners, board.cols, board.rows, grey);
    v.object_points.push_back(board_pts);
    v.image_points.push_back(corners);
    v.base_from_flange.push_back(reported);
    v.laser_frames.push_back(line_frame.image);
  }
  return v;
}

// Stages 2-4 on a set of board views: intrinsics (calibrateCamera), hand-eye (Tsai), then the
// joint refinement, with the figures the gate judges.
struct Solution {
  Calibration calibration;
  std::vector<Pose> camera_from_board;  // per image, tied to the arm
  std::vector<double> image_rms;        // px, per image, under the joint model
  double hand_eye_mm = 0, hand_eye_deg = 0;  // RMS spread of the board's pose in the base over images
};

// Stage 2: the intrinsics (calibrateCamera), with each image's board pose as it finds it. k3 stays
// 0 (an 8.5 mm lens needs no sixth-order term) and so do the tangential terms: on a good lens they
// are under a tenth of a pixel, and fitting them lets the principal point wander by pixels along
// with them (a 2.8 px drift measured here turned into 0.14 degrees of hand-eye error).
struct BoardPoses {
  std::vector<cv::Mat> rvecs, tvecs;  // camera_from_board per image
};
BoardPoses fit_intrinsics(const BoardViews& v, cv::Size image_size, Calibration& cal) {
  cv::Mat k, dist;
  BoardPoses poses;
  const double rms = cv::calibrateCamera(v.object_points, v.image_points, image_size, k, dist, poses.rvecs, poses.tvecs,
                                         cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST,
                                         cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  cal.camera.width = image_size.width;
  cal.camera.height = image_size.height;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) cal.camera.K(i, j) = k.at<double>(i, j);
  for (int i = 0; i < 5; ++i) cal.camera.dist[i] = dist.at<double>(i);
  cal.reprojection_px = rms;
  cal.images = int(v.size());
  return poses;
}

// Stage 3: the hand-eye (Tsai: gripper = flange, target = board), then the world (the board's
// frame on the table) in the robot base, averaged over the images.
void fit_hand_eye(const BoardViews& v, const BoardSpec& board, const BoardPoses& poses, Calibration& cal) {
  std::vector<cv::Mat> r_g2b, t_g2b, r_t2c, t_t2c;
  std::vector<Pose> camera_from_board;
  for (size_t i = 0; i < poses.rvecs.size(); ++i) {
    cv::Mat r, t;
    cv::eigen2cv(Eigen::Matrix3d(v.base_from_flange[i].topLeftCorner<3, 3>()), r);
    cv::eigen2cv(Eigen::Vector3d(v.base_from_flange[i].topRightCorner<3, 1>()), t);
    r_g2b.push_back(r);
    t_g2b.push_back(t);
    cv::Mat rm;
    cv::Rodrigues(poses.rvecs[i], rm);
    r_t2c.push_back(rm);
    t_t2c.push_back(poses.tvecs[i]);
    camera_from_board.push_back(from_cv(poses.rvecs[i], poses.tvecs[i]));
  }
  cv::Mat r_c2g, t_c2g;
  cv::calibrateHandEye(r_g2b, t_g2b, r_t2c, t_t2c, r_c2g, t_c2g, cv::CALIB_HAND_EYE_TSAI);
  Eigen::Matrix3d rc;
  Eigen::Vector3d tc;
  cv::cv2eigen(r_c2g, rc);
  cv::cv2eigen(t_c2g, tc);
  cal.flange_from_camera = make_pose(rc, tc);
  std::vector<Pose> robot_from_world;
  const Pose board_from_world = rigid_inverse(board.world_from_board());
  for (size_t i = 0; i < camera_from_board.size(); ++i)
    robot_from_world.push_back(v.base_from_flange[i] * cal.flange_from_camera * camera_from_board[i] * board_from_world);
  cal.robot_from_world = average_pose(robot_from_world);
}

// Stage 4: Tsai's closed form and calibrateCamera's per-image poses leave the principal point and
// the distortion loosely pinned (they trade against each image's free pose). Refine everything
// together, with the camera poses tied to the arm's: twenty unknowns for all the corners.
JointModel refine_all_together(const BoardViews& v, const BoardSpec& board, Solution& sol) {
  Calibration& cal = sol.calibration;
  const Pose board_from_world = rigid_inverse(board.world_from_board());
  JointModel joint{cal.camera, cal.flange_from_camera, cal.robot_from_world * rigid_inverse(board_from_world)};
  double refined_rms = 0;
  joint = refine_jointly(joint, v.base_from_flange, v.object_points, v.image_points, &refined_rms);
  cal.camera = joint.camera;
  cal.flange_from_camera = joint.flange_from_camera;
  cal.robot_from_world = joint.robot_from_board * board_from_world;
  cal.reprojection_px = refined_rms;
  sol.image_rms = per_image_rms(joint, v.base_from_flange, v.object_points, v.image_points);
  for (size_t i = 0; i < v.size(); ++i)
    sol.camera_from_board.push_back(rigid_inverse(v.base_from_flange[i] * cal.flange_from_camera) * joint.robot_from_board);
  return joint;
}

// What the gate judges the hand-eye by: each image's own board pose (PnP with the refined
// intrinsics), carried into the base through the arm and the hand-eye, against the one board pose
// of the joint model.
void measure_hand_eye_residual(const BoardViews& v, const JointModel& joint, Solution& sol) {
  const Calibration& cal = sol.calibration;
  cv::Mat kk, dd;
  cv::eigen2cv(cal.camera.K, kk);
  dd = cv::Mat(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) dd.at<double>(i) = cal.camera.dist[i];
  double ss_mm = 0, ss_deg = 0, ss_height = 0;
  size_t corners = 0;
  const Pose world_from_robot = rigid_inverse(cal.robot_from_world);
  for (size_t i = 0; i < v.size(); ++i) {
    cv::Mat rv, tv;
    cv::solvePnP(v.object_points[i], v.image_points[i], kk, dd, rv, tv);
    const Pose robot_from_board = v.base_from_flange[i] * cal.flange_from_camera * from_cv(rv, tv);
    // The table's error where the parts stand: this image's board corners above the fitted plane.
    const Pose world_from_board = world_from_robot * robot_from_board;
    for (const cv::Point3f& p : v.object_points[i]) {
      ss_height += std::pow(transform_point(world_from_board, Eigen::Vector3d(p.x, p.y, p.z)).z(), 2);
      ++corners;
    }
    ss_mm += (robot_from_board.topRightCorner<3, 1>() - joint.robot_from_board.topRightCorner<3, 1>()).squaredNorm();
    const Eigen::AngleAxisd d(Eigen::Matrix3d(robot_from_board.topLeftCorner<3, 3>().transpose() *
                                              joint.robot_from_board.topLeftCorner<3, 3>()));
    ss_deg += std::pow(d.angle() / kDeg, 2);
  }
  sol.hand_eye_mm = std::sqrt(ss_mm / double(std::max<size_t>(1, v.size())));
  sol.hand_eye_deg = std::sqrt(ss_deg / double(std::max<size_t>(1, v.size())));
  sol.calibration.table_plane_rms_mm = std::sqrt(ss_height / double(std::max<size_t>(1, corners)));
}

// Stages 2-4 on one set of board views.
Solution solve(const BoardViews& v, const BoardSpec& board, cv::Size image_size) {
  Solution sol;
  const BoardPoses poses = fit_intrinsics(v, image_size, sol.calibration);
  fit_hand_eye(v, board, poses, sol.calibration);
  const JointModel joint = refine_all_together(v, board, sol);
  measure_hand_eye_residual(v, joint, sol);
  return sol;
}

// Solves, then drops the worst image while it is an outlier (a misdetected or misordered board,
// whose corners no single camera model explains) and enough images remain; solves again each time.
Solution solve_without_outliers(BoardViews& v, const BoardSpec& board, cv::Size image_size,
                                const CalibrationPlan& plan, CycleLog& log) {
  Solution sol = solve(v, board, image_size);
  while (int(v.size()) > plan.min_boards) {
    const auto worst = std::max_element(sol.image_rms.begin(), sol.image_rms.end());
    const double limit = std::max(plan.outlier_image_px, 4.0 * median_of(sol.image_rms));
    if (*worst <= limit) break;
    char line[160];
    std::snprintf(line, sizeof line, "calibration: board image %d dropped (%.2f px against a median of %.2f px)",
                  int(worst - sol.image_rms.begin()), *worst, median_of(sol.image_rms));
    log.event(line);
    v.drop(size_t(worst - sol.image_rms.begin()));
    sol = solve(v, board, image_size);
  }
  return sol;
}

// The gate: what is wrong with a solution, or "" when it may be used.
std::string gate(const Solution& sol, int boards, const CalibrationPlan& plan) {
  char b[200];
  if (boards < plan.min_boards) {
    std::snprintf(b, sizeof b, "the board was found in %d images; at least %d are needed", boards, plan.min_boards);
    return b;
  }
  if (!(sol.calibration.reprojection_px <= plan.max_reprojection_px)) {
    std::snprintf(b, sizeof b, "reprojection error %.3f px is over the %.2f px limit", sol.calibration.reprojection_px,
                  plan.max_reprojection_px);
    return b;
  }
  if (!(sol.hand_eye_mm <= plan.max_hand_eye_mm) || !(sol.hand_eye_deg <= plan.max_hand_eye_deg)) {
    std::snprintf(b, sizeof b, "hand-eye residual %.2f mm %.3f deg is over the %.2f mm %.2f deg limit", sol.hand_eye_mm,
                  sol.hand_eye_deg, plan.max_hand_eye_mm, plan.max_hand_eye_deg);
    return b;
  }
  return "";
}

// Stage 5: the light plane. Each line pixel's ray meets the board's plane (known from the same
// pose); a seeded RANSAC plane through those points, then least squares on its inliers.
void fit_light_plane(const BoardViews& v, const Solution& sol, const CalibrationPlan& plan, const Pose& flange_from_laser,
                     Calibration& cal, CalibrationOutcome& out) {
  std::vector<Eigen::Vector3d> pts;
  for (size_t i = 0; i < v.laser_frames.size(); ++i) {
    const Eigen::Vector3d n = sol.camera_from_board[i].block<3, 1>(0, 2);
    const Eigen::Vector3d o = sol.camera_from_board[i].topRightCorner<3, 1>();
    for (const StripePeak& p : find_stripe_peaks(v.laser_frames[i])) {
      const Eigen::Vector3d ray = pixel_ray(cal.camera, p.u, p.v);
      const double denom = n.dot(ray);
      if (std::abs(denom) < 1e-6) continue;
      pts.push_back(ray * (n.dot(o) / denom));
    }
  }
  out.laser_points = int(pts.size());
  const PlaneFit fit = robust_plane(pts, plan.plane_inlier_mm, plan.seed);
  if (fit.inliers < 100)
    throw CalibrationError("calibration: too few laser line points on the board (" + std::to_string(fit.inliers) +
                           " inliers; at least 100 are needed)");
  out.laser_inliers = fit.inliers;
  cal.laser_plane_in_camera = fit.plane;
  if (cal.laser_plane_in_camera[3] > 0) cal.laser_plane_in_camera = -cal.laser_plane_in_camera;
  cal.laser_plane_rms_mm = fit.rms;
  // The light's origin from the mounting drawing, moved onto the fitted plane.
  Eigen::Vector3d origin = transform_point(rigid_inverse(cal.flange_from_camera), flange_from_laser.topRightCorner<3, 1>());
  origin -= (cal.laser_plane_in_camera.head<3>().dot(origin) + cal.laser_plane_in_camera[3]) *
            cal.laser_plane_in_camera.head<3>();
  cal.laser_origin_in_camera = origin;
}

}  // namespace

CalibrationOutcome calibrate(Rig& rig, const BoardSpec& board, const CalibrationPlan& plan,
                             const Pose& flange_from_laser, CycleLog& log) {
  CalibrationOutcome out;
  // Reported only for a calibration that is kept.
  StageTimer stage(log, "calibrate", &rig.robot);
  const cv::Size image_size(rig.calibration.camera.width, rig.calibration.camera.height);
  std::string failure;
  for (int attempt = 0; attempt <= plan.retries; ++attempt) {
    if (attempt > 0) log.event("calibration rejected (" + failure + "); retrying with other poses");
    BoardViews views = collect_board_views(rig, board, plan, attempt, log);
    out.poses_tried += views.tried;
    out.boards_found = int(views.size());
    out.attempts = attempt + 1;
    if (int(views.size()) < std::max(plan.min_boards, 6)) {
      char b[160];
      std::snprintf(b, sizeof b, "the board was found in %d of %d poses; at least %d are needed", int(views.size()),
                    views.tried, plan.min_boards);
      failure = b;
      continue;
    }
    const Solution sol = solve_without_outliers(views, board, image_size, plan, log);
    out.hand_eye_residual_mm = sol.hand_eye_mm;
    out.hand_eye_residual_deg = sol.hand_eye_deg;
    out.boards_found = int(views.size());
    out.calibration = sol.calibration;
    failure = gate(sol, int(views.size()), plan);
    if (!failure.empty()) continue;
    Calibration& cal = out.calibration;
    cal.flange_from_tool = rig.calibration.flange_from_tool;  // from the gripper's drawing
    out.camera_from_board = sol.camera_from_board;
    out.base_from_flange = views.base_from_flange;
    for (const auto& c : views.image_points) {
      auto& kept = out.corners.emplace_back();
      for (const auto& p : c) kept.emplace_back(p.x, p.y);
    }
    fit_light_plane(views, sol, plan, flange_from_laser, cal, out);
    stage.done();
    char line[240];
    std::snprintf(line, sizeof line,
                  "calibrated from %d board images: reprojection %.3f px, hand-eye residual %.2f mm %.3f deg, "
                  "laser plane rms %.3f mm, table plane rms %.3f mm",
                  out.boards_found, cal.reprojection_px, sol.hand_eye_mm, sol.hand_eye_deg, cal.laser_plane_rms_mm,
                  cal.table_plane_rms_mm);
    log.event(line);
    return out;
  }
  stage.drop();
  throw CalibrationError("calibration failed after " + std::to_string(plan.retries + 1) + " attempts: " + failure +
                         "; check the board, its lighting and the poses (nothing was written)");
}

}  // namespace beamgrasp::robot
