// Typed errors of the input layer and the pipeline. Each names what was at fault (a file, a key, a
// view) so that a user can act on the message alone. Both derive from Error (kernels/error.hpp),
// which carries the exit status.
#pragma once

#include <string>

#include "kernels/error.hpp"

namespace beamgrasp {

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
