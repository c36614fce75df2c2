// One whole cycle over a robot bridge (docs/robot-bridge.md): the bridge started or connected, the
// hello exchanged, the cycle run against its arm, camera and laser, and on an error the stop sent
// and its confirmation recorded, as on the serial driver. Used by `beamgrasp run --robot bridge:...`.
#pragma once

#include <string>

#include "robot/aravis_camera.hpp"
#include "robot/bridge/bridge_link.hpp"
#include "robot/cycle/calibrate_rig.hpp"
#include "robot/cycle/log.hpp"
#include "robot/cycle/run_cycle.hpp"
#include "robot/runs/run_outcome.hpp"

namespace beamgrasp::robot {

struct BridgeRunSpec {
  std::string target;               // a command line, or tcp://HOST:PORT
  Calibration calibration;          // a bridge run is never calibrated on the fly
  Gripper gripper;
  ModelChoice model;                // robot/cycle/run_cycle.hpp
  LookAgain look;                   // robot/cycle/run_cycle.hpp
  double grip_force_n = 30.0;       // the close's force limit, sent with each close
  // "bridge": the bridge's `image` replies; "aravis:NAME": a GenICam camera on this host, each
  // frame stamped with the bridge's clock (a `pose` request) when it is triggered.
  std::string camera = "bridge";
  CameraFormat camera_format;       // an Aravis camera's
  BridgeTimeouts timeouts;
};

// Never throws for what the cycle can do wrong (motion refused, a fault, a bridge that dies or
// hangs, no grasp): see the outcome's failure_stage and exit_status. The pick's verdict is the
// cycle's own (the jaws' stop against the plan); a bridge that answers "verdict" (a simulator)
// adds the truth beside it (truth_geometric, truth_physics), which does not change the verdict.
RunOutcome run_bridge_cycle(const BridgeRunSpec& spec, CycleLog& log);

// Calibration over a bridge (`beamgrasp calibrate --robot bridge:...`): the board views flown
// from the nominal calibration (the rig's drawings: what to aim with before it is calibrated), as
// on the simulated rig (robot/cycle/calibrate_rig.hpp). Throws CalibrationError when the gate
// refuses, and the robot's errors after the stop was sent (the log says whether it was confirmed).
struct BridgeCalibrateSpec {
  std::string target;
  Calibration nominal;
  CalibrationPlan plan;
  Gripper gripper;
  std::string camera = "bridge";
  CameraFormat camera_format;       // an Aravis camera's
  BridgeTimeouts timeouts;
};
CalibrationOutcome calibrate_over_bridge(const BridgeCalibrateSpec& spec, CycleLog& log);

}  // namespace beamgrasp::robot
