// What a cycle reports while it runs and after: stages with their compute and motion time, and
// the events (re-centering, fallbacks, failures) in order.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "base/stopwatch.hpp"
#include "robot/interfaces.hpp"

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

// Times one stage of a cycle on the host (base/stopwatch.hpp) and on the robot (its motion
// seconds over the same span), and adds the report when the stage ends: at done(), or when it is
// left early (an error stops the cycle), so a failed stage still shows what it cost.
class StageTimer {
 public:
  StageTimer(CycleLog& log, std::string name, const Robot* robot = nullptr)
      : log_(log), name_(std::move(name)), robot_(robot), motion0_(robot ? robot->motion_seconds() : 0.0) {}
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;
  ~StageTimer() { done(); }

  void done() {
    if (done_) return;
    done_ = true;
    log_.stages.push_back({name_, host_.ms(), robot_ ? robot_->motion_seconds() - motion0_ : 0.0});
  }
  // The stage failed and is not to be reported (calibration reports only a calibration it keeps).
  void drop() { done_ = true; }

 private:
  CycleLog& log_;
  std::string name_;
  const Robot* robot_;
  double motion0_;
  Stopwatch host_;
  bool done_ = false;
};

}  // namespace beamgrasp::robot
