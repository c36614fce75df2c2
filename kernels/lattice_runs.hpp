// Runs of kept lattice points to intervals: the bookkeeping the silhouette carve
// (kernels/carve_ref.cpp) and the laser carve (engine/laser/laser_carve.cpp) share. Each walks a beam's
// lattice with its own test, and each boundary between a kept and a carved point is refined by
// bisection with that same test; what differs between them is only the test and which side of
// the final bracket an end is put on (the silhouette carve keeps the outside bound, so that a hull
// contains the object; the laser carve, which proves space empty, keeps the kept side).
// Included only from files built with the baseline flags (not the ISA variants): its inline
// functions must not be compiled with wider instructions than every caller's machine has.
#pragma once

#include <cmath>

namespace beamgrasp::kernels {

// Bisection between a coordinate the test keeps and one it carves, until they are at most `tol`
// apart; `kept` and `carved` end as the final bracket. keeps(s) is the test.
template <class Keeps>
inline void bisect_boundary(double& kept, double& carved, double tol, Keeps&& keeps) {
  while (std::fabs(carved - kept) > tol) {
    const double mid = 0.5 * (kept + carved);
    if (keeps(mid)) kept = mid;
    else carved = mid;
  }
}

// The intervals of a beam's kept runs, in order, into room for `capacity` of them. Past that,
// overflowed() is set, and first() / last() still span every run (what a caller that must not
// lose material keeps instead).
class RunList {
 public:
  RunList(double* ends, int capacity) : ends_(ends), capacity_(capacity) {}

  void add(double start, double end) {
    if (count_ == 0 && !overflow_) first_ = start;
    last_ = end;
    if (count_ < capacity_) {
      ends_[2 * count_] = start;
      ends_[2 * count_ + 1] = end;
      ++count_;
    } else {
      overflow_ = true;
    }
  }
  // Replaces the runs by one interval over all of them (the paper's single interval, or an
  // overflow's fallback). No effect when there are none.
  void span_all() {
    if (count_ == 0) return;
    ends_[0] = first_;
    ends_[1] = last_;
    count_ = 1;
  }

  int count() const { return count_; }
  bool overflowed() const { return overflow_; }
  double first() const { return first_; }
  double last() const { return last_; }

 private:
  double* ends_;
  int capacity_;
  int count_ = 0;
  bool overflow_ = false;
  double first_ = 0, last_ = 0;
};

}  // namespace beamgrasp::kernels
