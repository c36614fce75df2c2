// Typed errors of the input layer. Each names what was at fault (a file, a key, a view) so that a
// user can act on the message alone.
#pragma once

#include <stdexcept>
#include <string>

namespace beamgrasp {

// Bad input: a capture, mesh or parameter file that does not follow its format.
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, const std::string& what)
      : std::runtime_error(where + ": " + what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

// The data were read but the pipeline cannot go on (an empty silhouette, a model carved away).
class PipelineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace beamgrasp
