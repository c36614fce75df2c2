// One whole cycle on a controller over a serial line: the devices assembled (the RAPL driver, the
// robot and laser it drives, and a camera: rendered at the pose the controller reports, or a real
// one), the cycle run, and on an error the stop sent and its confirmation recorded. Used by
// `beamgrasp run --robot serial:DEVICE`.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "engine/observe/next_views.hpp"
#include "robot/cycle/calibrate_rig.hpp"
#include "robot/aravis_camera.hpp"
#include "robot/cycle/log.hpp"
#include "robot/runs/run_outcome.hpp"
#include "robot/sim/object_set.hpp"

namespace beamgrasp::robot {

struct SerialRunSpec {
  std::string device;                 // the serial device (a controller, or the emulator's pty)
  int baud = 115200;
  // "sim": the scene is rendered at the flange pose the controller reports; else an OpenCV
  // VideoCapture source (a device index or a path).
  std::string camera = "sim";
  CameraFormat camera_format;         // an Aravis camera's (--camera aravis:NAME)
  sim::SimObject object;              // the scene a rendered camera sees
  Pose world_from_object = Pose::Identity();
  Calibration calibration;            // a serial run is never calibrated on the fly
  Gripper gripper;
  ModelChoice model;                  // robot/cycle/run_cycle.hpp
  unsigned seed = 1;                  // the rendered camera's noise
  LookAgain look;                     // robot/cycle/run_cycle.hpp
  // The rendered camera sees the calibration checkerboard on the table instead of the object
  // (calibrate_over_serial), rendered as `calibrate --robot sim` renders it.
  bool board = false;
};

// The devices of a serial run, owned together, joined into a Rig with the run's calibration.
class SerialWorkcell {
 public:
  explicit SerialWorkcell(const SerialRunSpec& spec);
  ~SerialWorkcell();
  SerialWorkcell(const SerialWorkcell&) = delete;
  SerialWorkcell& operator=(const SerialWorkcell&) = delete;

  Rig rig();
  Robot& robot();
  bool simulated_camera() const;
  // The rendered camera's true mask of its last frame (empty function for a real camera).
  std::function<cv::Mat()> true_mask() const;

 private:
  struct Devices;
  std::unique_ptr<Devices> d_;
};

// Never throws for what the cycle can do wrong (motion refused, a fault, no grasp): see the
// outcome's failure_stage and exit_status. Throws InputError when the device cannot be opened.
RunOutcome run_serial_cycle(const SerialRunSpec& spec, CycleLog& log);

// Calibration over the serial line (`beamgrasp calibrate --robot serial:DEVICE`): the board views
// flown from spec.calibration, the nominal one (the rig's drawings), as on the simulated rig.
// Throws CalibrationError when the gate refuses, and the robot's errors after the stop was sent
// (the log says whether it was confirmed).
CalibrationOutcome calibrate_over_serial(const SerialRunSpec& spec, const CalibrationPlan& plan, CycleLog& log);

}  // namespace beamgrasp::robot
