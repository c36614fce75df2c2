// Calibration on the simulated rig: the checkerboard rendered on the table, shown to the camera by
// the arm, recovers the rig as built (which differs from its drawings), to the tolerances.
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

#include "engine/core/camera.hpp"
#include "robot/cycle/calibrate_rig.hpp"
#include "robot/sim/workcell.hpp"

namespace beamgrasp {
namespace {

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / std::numbers::pi;
}

struct Calibrated {
  robot::CalibrationOutcome outcome;
  sim::RigAsBuilt truth;
  robot::Calibration nominal;
  std::string events;
};

const Calibrated& calibrated() {
  static const Calibrated c = [] {
    static const robot::ArmKinematics arm(robot::default_arm_urdf(), "base", "flange");
    sim::WorkcellSettings ws;
    ws.render.noise_sigma = 1.0;
    ws.render.supersample = 3;
    sim::SimWorkcell cell(arm, {}, Pose::Identity(), ws, sim::Checkerboard{});
    robot::Rig rig = cell.rig(cell.nominal_calibration());
    robot::CycleLog log;
    Calibrated out;
    out.outcome = robot::calibrate(rig, robot::BoardSpec{}, robot::CalibrationPlan{}, cell.as_built.flange_from_laser, log);
    out.truth = cell.as_built;
    out.nominal = cell.nominal_calibration();
    for (const auto& e : log.events) out.events += e + "\n";
    return out;
  }();
  return c;
}

// One calibration, checked against every tolerance of the issue (one test: each of gtest's tests
// runs in its own process under ctest, and the calibration takes 20 s).
TEST(Calibration, RecoversTheRigAsBuiltWithinTheTolerances) {
  {  // CornersAndSummary
    const auto& c = calibrated();
    const robot::BoardSpec board;
    double ss = 0;
    int count = 0;
    for (size_t i = 0; i < c.outcome.camera_from_board.size(); ++i) {
      const Pose world_from_camera =
          rigid_inverse(c.truth.robot_from_world) * c.outcome.base_from_flange[i] * c.truth.flange_from_camera;
      for (int j = 0; j < board.rows; ++j)
        for (int q = 0; q < board.cols; ++q) {
          const Eigen::Vector3d pw = transform_point(board.world_from_board(), Eigen::Vector3d(q * board.square, j * board.square, 0));
          const auto uv = project(c.truth.camera, rigid_inverse(world_from_camera), pw);
          ASSERT_TRUE(uv);
          ss += (c.outcome.corners[i][size_t(j) * board.cols + q] - *uv).squaredNorm();
          ++count;
        }
    }
    const double corner_rms = std::sqrt(ss / count);
    EXPECT_LT(corner_rms, 0.15);
    const auto& cal = c.outcome.calibration;
    const Pose& fc = cal.flange_from_camera;
    std::printf("calibration: %d images, corners %.3f px rms from truth, reprojection %.3f px, hand-eye %.3f mm %.4f deg, "
                "table %.3f mm %.4f deg, laser plane rms %.3f mm\n",
                c.outcome.boards_found, corner_rms, cal.reprojection_px,
                (fc.topRightCorner<3, 1>() - c.truth.flange_from_camera.topRightCorner<3, 1>()).norm(),
                angle_deg(fc.topLeftCorner<3, 3>(), c.truth.flange_from_camera.topLeftCorner<3, 3>()),
                (cal.robot_from_world.topRightCorner<3, 1>() - c.truth.robot_from_world.topRightCorner<3, 1>()).norm(),
                angle_deg(cal.robot_from_world.topLeftCorner<3, 3>(), c.truth.robot_from_world.topLeftCorner<3, 3>()),
                cal.laser_plane_rms_mm);
  }
  {  // FindsTheBoardInMostPoses
    const auto& c = calibrated();
    EXPECT_GE(c.outcome.boards_found, 18) << "of " << c.outcome.poses_tried << "\n" << c.events;
  }
  {  // IntrinsicsReprojectUnderAThirdOfAPixel
    const auto& c = calibrated();
    EXPECT_LT(c.outcome.calibration.reprojection_px, 0.3);
    const CameraModel& k = c.outcome.calibration.camera;
    EXPECT_NEAR(k.fx(), c.truth.camera.fx(), 0.005 * c.truth.camera.fx());
    EXPECT_NEAR(k.cx(), c.truth.camera.cx(), 3.0);
    EXPECT_NEAR(k.cy(), c.truth.camera.cy(), 3.0);
    EXPECT_NEAR(k.dist[0], c.truth.camera.dist[0], 0.02);
  }
  {  // HandEyeRecoversTheCameraMountAsBuilt
    const auto& c = calibrated();
    const Pose& got = c.outcome.calibration.flange_from_camera;
    const Pose& truth = c.truth.flange_from_camera;
    const double mm = (got.topRightCorner<3, 1>() - truth.topRightCorner<3, 1>()).norm();
    const double deg = angle_deg(got.topLeftCorner<3, 3>(), truth.topLeftCorner<3, 3>());
    EXPECT_LT(mm, 0.5);
    EXPECT_LT(deg, 0.1);
    // It found the build, not the drawing: the drawing is further off than the tolerance.
    const Pose& drawn = c.nominal.flange_from_camera;
    EXPECT_GT((drawn.topRightCorner<3, 1>() - truth.topRightCorner<3, 1>()).norm(), 1.0);
    // And it stays consistent with the URDF (within the mounting tolerance of a few mm).
    EXPECT_LT((got.topRightCorner<3, 1>() - drawn.topRightCorner<3, 1>()).norm(), 8.0);
  }
  {  // TableFrameInTheRobotBase
    const auto& c = calibrated();
    const Pose& got = c.outcome.calibration.robot_from_world;
    const Pose& truth = c.truth.robot_from_world;
    EXPECT_LT((got.topRightCorner<3, 1>() - truth.topRightCorner<3, 1>()).norm(), 0.5);
    EXPECT_LT(angle_deg(got.topLeftCorner<3, 3>(), truth.topLeftCorner<3, 3>()), 0.1);
    // The table error it states (what the planner keeps the fingers further up by) is of the order
    // of the true table's height in the calibrated frame over the workspace.
    const double stated = c.outcome.calibration.table_plane_rms_mm;
    double worst = 0;
    for (double x : {-60.0, 60.0})
      for (double y : {-60.0, 60.0})
        worst = std::max(worst, std::abs(transform_point(rigid_inverse(got) * truth, Eigen::Vector3d(x, y, 0)).z()));
    std::printf("table plane: stated rms %.3f mm, the true table within %.3f mm over the workspace\n", stated, worst);
    EXPECT_GT(stated, 0.0);
    EXPECT_LT(stated, 0.5);
    EXPECT_GE(3 * stated + 0.05, worst);
    // The file keeps it, and refuses a negative one naming the key.
    const auto file = std::filesystem::temp_directory_path() / "beamgrasp-table-error-calibration.json";
    robot::write_calibration(file, c.outcome.calibration);
    EXPECT_DOUBLE_EQ(robot::read_calibration(file).table_plane_rms_mm, stated);
    nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
    j["fit"]["table_plane_rms_mm"] = -1.0;
    try {
      robot::calibration_from_json(j, file);
      ADD_FAILURE() << "a negative table error was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("fit.table_plane_rms_mm"), std::string::npos) << e.what();
    }
    std::filesystem::remove(file);
  }
  {  // LaserPlaneNormalWithinATenthOfADegree
    const auto& c = calibrated();
    const Eigen::Vector3d got = c.outcome.calibration.laser_plane_in_camera.head<3>();
    const Eigen::Vector3d truth = c.truth.laser_plane_in_camera.head<3>();
    const double deg = std::acos(std::min(1.0, std::abs(got.dot(truth)))) * 180.0 / std::numbers::pi;
    EXPECT_LT(deg, 0.1);
    // The plane's offset: the point where it crosses the optical axis agrees within 0.5 mm.
    const double z_got = -c.outcome.calibration.laser_plane_in_camera[3] / got.z();
    const double z_truth = -c.truth.laser_plane_in_camera[3] / truth.z();
    EXPECT_NEAR(z_got, z_truth, 0.5);
    EXPECT_LT(c.outcome.calibration.laser_plane_rms_mm, 0.1);
  }
}

}  // namespace
}  // namespace beamgrasp

namespace beamgrasp {
namespace {

// Seed 5's noise makes OpenCV return one board's corners in the wrong order: calibrated with it,
// the joint fit reached 52 px and the cycle went on. The gate drops that image (one image, far
// off every other) and the solution passes; the rig as built is still recovered.
TEST(CalibrationGate, AMisorderedBoardIsDroppedAndSeed5Calibrates) {
  static const robot::ArmKinematics arm(robot::default_arm_urdf(), "base", "flange");
  sim::WorkcellSettings ws;
  ws.render.noise_sigma = 1.0;
  ws.render.supersample = 3;
  ws.render.seed = 5;
  sim::SimWorkcell cell(arm, {}, Pose::Identity(), ws, sim::Checkerboard{});
  robot::Rig rig = cell.rig(cell.nominal_calibration());
  robot::CycleLog log;
  robot::CalibrationPlan plan;
  plan.seed = 5;
  const robot::CalibrationOutcome out = robot::calibrate(rig, robot::BoardSpec{}, plan, cell.as_built.flange_from_laser, log);
  std::string events;
  for (const auto& e : log.events) events += e + "\n";
  EXPECT_NE(events.find("dropped"), std::string::npos) << events;
  EXPECT_LE(out.calibration.reprojection_px, plan.max_reprojection_px);
  EXPECT_GE(out.boards_found, plan.min_boards);
  EXPECT_LE(out.hand_eye_residual_mm, plan.max_hand_eye_mm);
  EXPECT_LT((out.calibration.flange_from_camera.topRightCorner<3, 1>() - cell.as_built.flange_from_camera.topRightCorner<3, 1>()).norm(), 0.5);
  EXPECT_LT(angle_deg(out.calibration.flange_from_camera.topLeftCorner<3, 3>(), cell.as_built.flange_from_camera.topLeftCorner<3, 3>()), 0.1);
}

// A gate no solution can pass (too many boards asked for) is retried with other poses, then the
// calibration is refused with a message that says what was wrong; nothing is returned.
TEST(CalibrationGate, ASolutionOutsideTheGateIsRefusedAfterTheRetries) {
  static const robot::ArmKinematics arm(robot::default_arm_urdf(), "base", "flange");
  sim::WorkcellSettings ws;
  ws.render.noise_sigma = 1.0;
  sim::SimWorkcell cell(arm, {}, Pose::Identity(), ws, sim::Checkerboard{});
  robot::Rig rig = cell.rig(cell.nominal_calibration());
  robot::CycleLog log;
  robot::CalibrationPlan plan;
  plan.poses = 8;
  plan.min_boards = 12;  // 8 poses can never give 12 boards
  plan.retries = 1;
  try {
    robot::calibrate(rig, robot::BoardSpec{}, plan, cell.as_built.flange_from_laser, log);
    FAIL() << "a calibration from 8 poses passed a gate of 12 boards";
  } catch (const robot::CalibrationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("at least 12"), std::string::npos) << what;
    EXPECT_NE(what.find("2 attempts"), std::string::npos) << what;
  }
  std::string events;
  for (const auto& e : log.events) events += e + "\n";
  EXPECT_NE(events.find("retrying with other poses"), std::string::npos) << events;
}

}  // namespace
}  // namespace beamgrasp
