// The one error family of beamgrasp: every error the library throws for a user to act on derives
// from Error and carries the exit status the program maps it to, so the command line catches it
// once (app/main.cpp). It sits in base/, below every layer, so that the kernels' run-time dispatch
// throws the same family as the readers. The robot's errors (RobotError and its kinds) derive from
// it in robot/serial/robot_error.hpp.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace beamgrasp {

// The program's documented exit statuses (beamgrasp --help), the only place they are numbered.
enum class ExitStatus : int { Ok = 0, BadInput = 1, Usage = 2, Pipeline = 3, Internal = 4, Robot = 5 };

class Error : public std::runtime_error {
 public:
  Error(ExitStatus status, const std::string& what) : std::runtime_error(what), status_(status) {}
  ExitStatus exit_status() const { return status_; }

 private:
  ExitStatus status_;
};

// Bad input: a capture, mesh or parameter file that does not follow its format (exit 1).
class InputError : public Error {
 public:
  InputError(std::string where, const std::string& what)
      : Error(ExitStatus::BadInput, where + ": " + what), where_(std::move(where)), detail_(what) {}
  const std::string& where() const { return where_; }   // the file, key or option at fault
  const std::string& detail() const { return detail_; }  // what is wrong with it

 private:
  std::string where_, detail_;
};

// The data were read but the pipeline cannot go on (an empty silhouette, a model carved away; exit 3).
class PipelineError : public Error {
 public:
  explicit PipelineError(const std::string& what) : Error(ExitStatus::Pipeline, what) {}
};

}  // namespace beamgrasp
