// Typed errors of the controller link (libfranka's pattern): each carries the command at fault and
// the last state the controller reported.
#pragma once

#include <string>

#include "base/error.hpp"

namespace beamgrasp::robot {

// Exit status 5: the robot refused a motion, faulted, or could not be reached.
class RobotError : public Error {
 public:
  RobotError(const std::string& kind, std::string command, std::string last_state, const std::string& what)
      : Error(ExitStatus::Robot, kind + " error in '" + command + "': " + what + " (last state: " + last_state + ")"),
        command_(std::move(command)),
        last_state_(std::move(last_state)),
        detail_(what) {}
  const std::string& command() const { return command_; }
  const std::string& last_state() const { return last_state_; }
  const std::string& detail() const { return detail_; }  // the `what` it was made with

 private:
  std::string command_, last_state_, detail_;
};

#define BEAMGRASP_ROBOT_ERROR(Name, kind)                                                 \
  class Name : public RobotError {                                                        \
   public:                                                                                \
    Name(std::string command, std::string last_state, const std::string& what)            \
        : RobotError(kind, std::move(command), std::move(last_state), what) {}            \
  };
BEAMGRASP_ROBOT_ERROR(ConnectionError, "connection")  // the link is gone
BEAMGRASP_ROBOT_ERROR(ProtocolError, "protocol")      // a reply that does not parse or match
BEAMGRASP_ROBOT_ERROR(MotionError, "motion")          // the controller refused or aborted a motion
BEAMGRASP_ROBOT_ERROR(TimeoutError, "timeout")        // no reply in time
#undef BEAMGRASP_ROBOT_ERROR

}  // namespace beamgrasp::robot
