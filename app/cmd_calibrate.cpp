// `beamgrasp calibrate --robot sim --out FILE`: camera intrinsics, camera-to-wrist (Tsai) and the
// laser plane from a checkerboard on the table, written as one calibration file. On the simulated
// rig the result is also compared with the rig as built.
#include <cstdio>
#include <numbers>

#include <Eigen/Geometry>

#include "app/commands.hpp"
#include "base/error.hpp"
#include "io/output_folder.hpp"
#include "robot/cycle/calibrate_rig.hpp"
#include "robot/sim/workcell.hpp"

namespace beamgrasp::app {

namespace {
struct CalibrateOptions {
  std::string robot = "sim", out;
  unsigned seed = 1;
  int poses = 30;
};
}  // namespace

std::function<ExitStatus()> add_calibrate_command(CLI::App& app) {
  auto opt = std::make_shared<CalibrateOptions>();
  CLI::App* sub = app.add_subcommand("calibrate", "Calibrate the rig from a checkerboard on the table and write the "
                                                  "calibration file (camera, camera-to-wrist, table, laser plane)");
  sub->add_option("--robot", opt->robot, "sim (the simulated rig renders the board)")->check(CLI::IsMember({"sim"}));
  sub->add_option("--out", opt->out, "Calibration file to write (atomically)")->required();
  sub->add_option("--seed", opt->seed, "Seed of the sensor noise");
  sub->add_option("--poses", opt->poses, "Board views to take")->check(CLI::Range(6, 200));
  return [opt]() {
    io::check_output_file(opt->out);  // before the 20 s of board views
    const robot::ArmKinematics arm(robot::default_arm_urdf(), "base", "flange");
    sim::WorkcellSettings ws;
    ws.render.supersample = 3;
    ws.render.noise_sigma = 1.0;
    ws.render.seed = opt->seed;
    sim::SimWorkcell board(arm, {}, Pose::Identity(), ws, sim::Checkerboard{});
    robot::Rig rig = board.rig(board.nominal_calibration());
    robot::CycleLog log;
    log.progress = [](const std::string& line) { std::printf("%s\n", line.c_str()); };
    robot::CalibrationPlan plan;
    plan.poses = opt->poses;
    plan.seed = opt->seed;
    const robot::CalibrationOutcome r =
        robot::calibrate(rig, robot::BoardSpec{}, plan, board.as_built.flange_from_laser, log);
    robot::write_calibration(opt->out, r.calibration);
    const auto& c = r.calibration;
    const auto& t = board.as_built;
    auto deg = [](const Pose& a, const Pose& b) {
      return Eigen::AngleAxisd(Eigen::Matrix3d(a.topLeftCorner<3, 3>().transpose() * b.topLeftCorner<3, 3>())).angle() *
             180.0 / std::numbers::pi;
    };
    const double plane_deg =
        std::acos(std::min(1.0, std::abs(c.laser_plane_in_camera.head<3>().dot(t.laser_plane_in_camera.head<3>())))) *
        180.0 / std::numbers::pi;
    std::printf("wrote %s: %d of %d board views, reprojection %.3f px, laser plane rms %.3f mm (%d of %d points)\n",
                opt->out.c_str(), r.boards_found, r.poses_tried, c.reprojection_px, c.laser_plane_rms_mm,
                r.laser_inliers, r.laser_points);
    std::printf("against the rig as built: camera-to-wrist %.3f mm %.3f deg, table %.3f mm %.3f deg, laser normal %.3f deg\n",
                (c.flange_from_camera.topRightCorner<3, 1>() - t.flange_from_camera.topRightCorner<3, 1>()).norm(),
                deg(c.flange_from_camera, t.flange_from_camera),
                (c.robot_from_world.topRightCorner<3, 1>() - t.robot_from_world.topRightCorner<3, 1>()).norm(),
                deg(c.robot_from_world, t.robot_from_world), plane_deg);
    return ExitStatus::Ok;
  };
}

}  // namespace beamgrasp::app
