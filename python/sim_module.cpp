// beamgrasp.sim: the simulated workcell of `beamgrasp run --robot sim`, driven from Python one
// device call at a time, as a robot bridge drives its arm (examples/bridge/sim_bridge.py). The
// scene is the one run_sim_cycle builds for the same object, pose, seed and errors
// (robot/runs/sim_run.hpp), so a cycle over the bridge sees what the in-process cycle sees.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "base/error.hpp"
#include "io/grasp_io.hpp"
#include "python/bindings.hpp"
#include "robot/runs/sim_run.hpp"
#include "robot/sim/object_meshes.hpp"

namespace beamgrasp::python {

namespace {

// One simulated workcell, its devices addressed by the bridge's requests.
class PyWorkcell {
 public:
  explicit PyWorkcell(const sim::SimRunSpec& spec)
      : scene_(std::make_unique<sim::SimRunScene>(spec)), cell_(&scene_->cell()) {}
  // The calibration board on the table instead of an object.
  explicit PyWorkcell(unsigned board_seed) : board_(sim::board_workcell(board_seed)), cell_(board_.get()) {}

  void set_tool(const Pose& flange_from_tool) { tool_from_flange_ = rigid_inverse(flange_from_tool); flange_from_tool_ = flange_from_tool; }

  // Seconds on the simulated clock the motion takes (0 when it does not wait).
  // The flange's pose when given (the bridge request's robot_from_flange: no tool offset to undo).
  double move_to(const std::optional<Pose>& robot_from_tool, const std::optional<Pose>& robot_from_flange,
                 const std::string& motion, double speed_mm_s, const std::string& name, bool wait) {
    if (motion != "joint" && motion != "straight") throw InputError("motion", "'" + motion + "' is not joint or straight");
    if (!robot_from_tool && !robot_from_flange) throw InputError("move_to", "give robot_from_tool or robot_from_flange");
    const Pose flange = robot_from_flange ? *robot_from_flange : Pose(*robot_from_tool * tool_from_flange_);
    const double before = robot().motion_seconds();
    py::gil_scoped_release release;
    robot().move(flange, motion == "straight" ? robot::MotionKind::Straight : robot::MotionKind::Joint, name,
                 speed_mm_s, wait);
    return robot().motion_seconds() - before;
  }
  double wait() {
    const double before = robot().motion_seconds();
    robot().wait_until_stopped();
    return robot().motion_seconds() - before;
  }
  py::dict pose(std::optional<double> at) {
    py::dict d;
    const robot::RobotState s = robot().state();
    const Pose flange = at ? robot().flange_at(*at) : s.base_from_flange;
    d["robot_from_flange"] = flange;
    d["robot_from_tool"] = Pose(flange * flange_from_tool_);
    d["time"] = s.time_s;
    d["moving"] = s.moving;
    d["width"] = s.gripper_width;
    return d;
  }
  double gripper_close(double width) {
    py::gil_scoped_release release;
    return robot().close_gripper(width);
  }
  void gripper_open(double width) { robot().open_gripper(width); }
  void laser(bool on) { cell_->laser.set(on); }
  py::dict grab() {
    robot::Frame f;
    {
      py::gil_scoped_release release;
      f = cell_->camera.grab();
    }
    py::dict d;
    d["image"] = array_from_image(f.image);
    d["time"] = f.time_s;
    return d;
  }
  bool stop() { return robot().stop(); }
  py::dict verdict() {
    if (!scene_) throw InputError("verdict", "the board on the table is not picked");
    sim::HoldTruth t;
    {
      py::gil_scoped_release release;
      t = sim::judge_last_close(*scene_);
    }
    py::dict d;
    d["held"] = t.physics ? *t.physics : t.pad_rays;
    d["pad_rays"] = t.pad_rays;
    d["detail"] = t.physics ? t.physics_detail : std::string(t.pad_rays ? "pad rays: held" : "pad rays: not held");
    d["true_width"] = robot().last_closing().width;
    return d;
  }
  double frame_period_s() const { return cell_->camera.frame_period_s(); }
  double motion_seconds() const { return cell_->robot.motion_seconds(); }
  Pose world_from_object() const { return scene_ ? scene_->world_from_object() : Pose::Identity(); }

 private:
  sim::SimRobot& robot() { return cell_->robot; }

  std::unique_ptr<sim::SimRunScene> scene_;
  std::unique_ptr<sim::SimWorkcell> board_;
  sim::SimWorkcell* cell_;
  Pose flange_from_tool_ = Pose::Identity(), tool_from_flange_ = Pose::Identity();
};

sim::SimRunSpec scene_spec(const std::string& object, const std::string& pose, unsigned seed, double pose_error_mm,
                           double pose_error_deg, double laser_timing_ms, bool physics,
                           const std::optional<std::string>& gripper) {
  if (!(pose_error_mm >= 0 && pose_error_mm <= 20)) throw InputError("pose_error_mm", "must be in 0 .. 20");
  if (!(pose_error_deg >= 0 && pose_error_deg <= 10)) throw InputError("pose_error_deg", "must be in 0 .. 10");
  if (!(laser_timing_ms >= -200 && laser_timing_ms <= 200)) throw InputError("laser_timing_ms", "must be in -200 .. 200");
  sim::SimRunSpec spec;
  spec.object = sim::sim_object(object);
  spec.pose = sim::pose_kind(pose);
  spec.seed = seed;
  spec.errors.pose_mm = pose_error_mm;
  spec.errors.pose_deg = pose_error_deg;
  spec.errors.laser_timing_ms = laser_timing_ms;
  spec.physics = physics;
  if (gripper) spec.gripper = io::read_gripper(*gripper);
  return spec;
}

}  // namespace

void define_sim(py::module_& sim) {
  py::class_<PyWorkcell>(sim, "Workcell",
                         "The simulated workcell with one object on the table, as `beamgrasp run --robot sim` builds "
                         "it for the same object, pose, seed and errors")
      .def(py::init([](const std::string& object, const std::string& pose, unsigned seed, double pose_error_mm,
                       double pose_error_deg, double laser_timing_ms, bool physics,
                       const std::optional<std::string>& gripper, bool board) {
             if (board) return std::make_unique<PyWorkcell>(seed);
             return std::make_unique<PyWorkcell>(
                 scene_spec(object, pose, seed, pose_error_mm, pose_error_deg, laser_timing_ms, physics, gripper));
           }),
           py::arg("object") = "hexnut", py::arg("pose") = "flat", py::arg("seed") = 1u, py::arg("pose_error_mm") = 0.0,
           py::arg("pose_error_deg") = 0.0, py::arg("laser_timing_ms") = 0.0, py::arg("physics") = true,
           py::arg("gripper") = std::nullopt, py::arg("board") = false,
           "board=True: the calibration checkerboard on the table instead of an object, as `calibrate --robot sim` "
           "renders it for the same seed")
      .def("set_tool", &PyWorkcell::set_tool, py::arg("flange_from_tool"),
           "The tool on the flange (the host's calibration): poses in and out are the tool's")
      .def("move_to", &PyWorkcell::move_to, py::arg("robot_from_tool") = std::nullopt,
           py::arg("robot_from_flange") = std::nullopt, py::arg("motion") = "joint",
           py::arg("speed_mm_s") = 0.0, py::arg("name") = "", py::arg("wait") = true,
           "Moves the tool; returns the simulated seconds (raises MotionError for a move the arm cannot make)")
      .def("wait", &PyWorkcell::wait, "Until a motion that did not wait has ended; returns its seconds")
      .def("pose", &PyWorkcell::pose, py::arg("at") = std::nullopt,
           "{'robot_from_tool', 'robot_from_flange', 'time', 'moving', 'width'}; with `at`, the reported pose at that time")
      .def("gripper_close", &PyWorkcell::gripper_close, py::arg("width"), "Returns the width where the jaws stopped")
      .def("gripper_open", &PyWorkcell::gripper_open, py::arg("width"))
      .def("laser", &PyWorkcell::laser, py::arg("on"))
      .def("grab", &PyWorkcell::grab, "{'image': H x W (laser off) or H x W x 3 BGR (laser on), 'time'}")
      .def("stop", &PyWorkcell::stop)
      .def("verdict", &PyWorkcell::verdict,
           "The truth of the last close: {'held' (physics), 'pad_rays', 'detail', 'true_width'}")
      .def_property_readonly("frame_period_s", &PyWorkcell::frame_period_s)
      .def_property_readonly("motion_seconds", &PyWorkcell::motion_seconds, "The arm's motion time so far (simulated s)")
      .def_property_readonly("world_from_object", &PyWorkcell::world_from_object);
}

}  // namespace beamgrasp::python
