// The one error family of beamgrasp: every error the library throws for a user to act on derives
// from Error and carries the exit status the program maps it to, so the command line catches it
// once (app/main.cpp). It sits in the bottom layer so that every layer, the kernels' run-time
// dispatch included, throws the same family. The typed errors are in engine/core/errors.hpp
// (InputError, PipelineError) and robot/serial/errors.hpp (RobotError and its kinds).
#pragma once

#include <stdexcept>
#include <string>

namespace beamgrasp {

// The program's documented exit statuses (beamgrasp --help).
enum class ExitStatus : int { Ok = 0, BadInput = 1, Usage = 2, Pipeline = 3, Internal = 4, Robot = 5 };

class Error : public std::runtime_error {
 public:
  Error(ExitStatus status, const std::string& what) : std::runtime_error(what), status_(status) {}
  ExitStatus exit_status() const { return status_; }

 private:
  ExitStatus status_;
};

}  // namespace beamgrasp
