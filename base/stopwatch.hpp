// The one way beamgrasp times its stages: a steady clock started at construction. Every stage
// time the program reports (model.json, grasp.json, run.json, the benchmarks' stage columns) is
// one of these, so they all mean the same thing: host wall time, monotonic, never the calendar.
#pragma once

#include <chrono>

namespace beamgrasp {

class Stopwatch {
 public:
  using Clock = std::chrono::steady_clock;

  double ms() const { return std::chrono::duration<double, std::milli>(Clock::now() - start_).count(); }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  Clock::time_point start_ = Clock::now();
};

}  // namespace beamgrasp
