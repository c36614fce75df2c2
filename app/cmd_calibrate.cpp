// `beamgrasp calibrate --robot sim|bridge:... --out FILE`: camera intrinsics, camera-to-wrist (Tsai) and the
// laser plane from a checkerboard on the table, written as one calibration file. On the simulated
// rig the result is also compared with the rig as built.
#include <cstdio>
#include <numbers>

#include <Eigen/Geometry>

#include "app/commands.hpp"
#include "base/error.hpp"
#include "io/output_folder.hpp"
#include "robot/cycle/calibrate_rig.hpp"
#include "engine/core/printable_text.hpp"
#include "robot/runs/bridge_run.hpp"
#include "robot/runs/serial_run.hpp"
#include "robot/runs/sim_run.hpp"
#include "robot/sim/workcell.hpp"

namespace beamgrasp::app {

namespace {
struct CalibrateOptions {
  std::string robot = "sim", out, nominal, camera = "bridge";
  robot::CameraFormat camera_format;
  unsigned seed = 1;
  int poses = 30;
  int baud = 115200;
};

void print_fit(const std::string& out, const robot::CalibrationOutcome& r) {
  const robot::Calibration& c = r.calibration;
  std::printf("wrote %s: %d of %d board views, reprojection %.3f px, laser plane rms %.3f mm (%d of %d points)\n",
              printable(out).c_str(), r.boards_found, r.poses_tried, c.reprojection_px, c.laser_plane_rms_mm,
              r.laser_inliers, r.laser_points);
}
}  // namespace

std::function<ExitStatus()> add_calibrate_command(CLI::App& app) {
  auto opt = std::make_shared<CalibrateOptions>();
  CLI::App* sub = app.add_subcommand("calibrate", "Calibrate the rig from a checkerboard on the table and write the "
                                                  "calibration file (camera, camera-to-wrist, table, laser plane)");
  sub->add_option("--robot", opt->robot,
                  "sim (the simulated rig renders the board); serial:DEVICE (a controller; --camera sim renders the "
                  "board at the pose it reports); or bridge:COMMAND / bridge:tcp://HOST:PORT (any arm through a "
                  "robot bridge, docs/robot-bridge.md, with the board on its table)")
      ->check([](const std::string& v) {
        const bool device = (v.rfind("bridge:", 0) == 0 || v.rfind("serial:", 0) == 0) && v.size() > 7;
        return v == "sim" || device ? std::string() : "expected sim, serial:DEVICE or bridge:COMMAND";
      });
  sub->add_option("--baud", opt->baud, "serial: baud rate")->check(CLI::IsMember({9600, 19200, 38400, 57600, 115200}));
  sub->add_option("--nominal", opt->nominal,
                  "serial, bridge: the rig's drawings as a calibration file (what the board views are aimed with); default: "
                  "the default rig's");
  sub->add_option("--camera", opt->camera,
                  "bridge: 'bridge' (its image replies); serial: 'sim' (rendered at the reported pose, the default) or "
                  "an OpenCV VideoCapture source; either: aravis:NAME (a GenICam camera here)");
  sub->add_option("--pixel-format", opt->camera_format.pixel_format, "aravis cameras: a GenICam pixel format; auto: colour");
  sub->add_option("--exposure-us", opt->camera_format.exposure_us, "aravis cameras: the exposure, microseconds (0: as set)")
      ->check(CLI::Range(0.0, 10e6));
  sub->add_option("--out", opt->out, "Calibration file to write (atomically)")->required();
  sub->add_option("--seed", opt->seed, "Seed of the sensor noise");
  sub->add_option("--poses", opt->poses, "Board views to take")->check(CLI::Range(6, 200));
  return [opt]() {
    io::check_output_file(opt->out);  // before the 20 s of board views
    robot::CycleLog log;
    log.progress = [](const std::string& line) { std::printf("%s\n", line.c_str()); };
    robot::CalibrationPlan plan;
    plan.poses = opt->poses;
    plan.seed = opt->seed;
    const robot::Calibration nominal = opt->nominal.empty() ? sim::nominal_calibration(sim::default_arm())
                                                            : robot::read_calibration(opt->nominal);
    if (opt->robot.rfind("serial:", 0) == 0) {
      // A controller on a serial line; the camera renders the board at the pose it reports, or is real.
      robot::SerialRunSpec spec;
      spec.device = opt->robot.substr(7);
      spec.baud = opt->baud;
      spec.camera = opt->camera == "bridge" ? "sim" : opt->camera;
      spec.camera_format = opt->camera_format;
      spec.calibration = nominal;
      spec.seed = opt->seed;
      spec.board = true;
      const robot::CalibrationOutcome r = robot::calibrate_over_serial(spec, plan, log);
      robot::write_calibration(opt->out, r.calibration);
      print_fit(opt->out, r);
      return ExitStatus::Ok;
    }
    if (opt->robot.rfind("bridge:", 0) == 0) {
      // The board views flown over the bridge, aimed with the nominal calibration.
      robot::BridgeCalibrateSpec spec;
      spec.target = opt->robot.substr(7);
      spec.nominal = nominal;
      spec.plan = plan;
      if (opt->camera != "bridge") spec.camera = opt->camera;
      spec.camera_format = opt->camera_format;
      const robot::CalibrationOutcome r = robot::calibrate_over_bridge(spec, log);
      robot::write_calibration(opt->out, r.calibration);
      print_fit(opt->out, r);
      return ExitStatus::Ok;
    }
    const std::unique_ptr<sim::SimWorkcell> cell = sim::board_workcell(opt->seed);
    sim::SimWorkcell& board = *cell;
    robot::Rig rig = board.rig(board.nominal_calibration());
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
    print_fit(opt->out, r);
    std::printf("against the rig as built: camera-to-wrist %.3f mm %.3f deg, table %.3f mm %.3f deg, laser normal %.3f deg\n",
                (c.flange_from_camera.topRightCorner<3, 1>() - t.flange_from_camera.topRightCorner<3, 1>()).norm(),
                deg(c.flange_from_camera, t.flange_from_camera),
                (c.robot_from_world.topRightCorner<3, 1>() - t.robot_from_world.topRightCorner<3, 1>()).norm(),
                deg(c.robot_from_world, t.robot_from_world), plane_deg);
    return ExitStatus::Ok;
  };
}

}  // namespace beamgrasp::app
