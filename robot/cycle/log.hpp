// What a cycle reports while it runs and after: stages with their compute and motion time, and
// the events (re-centering, fallbacks, failures) in order.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace beamgrasp::robot {

struct StageReport {
  std::string name;
  double wall_ms = 0;      // host time (in simulation it includes rendering the camera's frames)
  double motion_s = 0;     // the robot's time: motion, gripper and exposures
};

struct CycleLog {
  std::vector<StageReport> stages;
  std::vector<std::string> events;
  std::function<void(const std::string&)> progress;  // one line per step, for the terminal

  void event(const std::string& e) {
    events.push_back(e);
    if (progress) progress(e);
  }
};

}  // namespace beamgrasp::robot
