// II.E The beam volume: two stacks of square beams, one along world X, one along world Y, filling
// the capture's workspace. What is fixed for a scene (BeamModel: the beams' geometry and lattice)
// lives apart from what a run writes (BeamData: each beam's occupied intervals), as MuJoCo keeps
// mjModel apart from mjData.
#pragma once

#include <algorithm>
#include <vector>

#include <Eigen/Core>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/core/capture.hpp"
#include "engine/core/huge_pages.hpp"
#include "kernels/carve.hpp"
#include "kernels/carve_skip.hpp"
#include "kernels/dispatch.hpp"

namespace beamgrasp {

struct BeamModel {
  Eigen::Vector3d lo, hi;        // mm, the workspace box
  double beam_size = 2.0;        // mm, square cross-section side
  int nx = 0, ny = 0, nz = 0;    // beams across x, y, z
  double lattice_step = 0.2;     // mm, along every beam
  // Beam b < nx_beams() runs along x at (y_j, z_k), b = k * ny + j; the rest run along y at
  // (x_i, z_k), b = nx_beams() + k * nx + i.
  int nx_beams() const { return ny * nz; }
  int ny_beams() const { return nx * nz; }
  int beam_count() const { return nx_beams() + ny_beams(); }
  double x_centre(int i) const { return lo.x() + (i + 0.5) * beam_size; }
  double y_centre(int j) const { return lo.y() + (j + 0.5) * beam_size; }
  double z_centre(int k) const { return lo.z() + (k + 0.5) * beam_size; }
  kernels::BeamLine line(int b) const;
  // Axis range of beam b: (lo, hi) of its axis.
  double axis_lo(int b) const { return b < nx_beams() ? lo.x() : lo.y(); }
  double axis_hi(int b) const { return b < nx_beams() ? hi.x() : hi.y(); }
};

// The beams filling `ws` at `beam_size` (the workspace is divided into whole beams; a remainder
// smaller than a beam is left out evenly on both sides). lattice_step: no coarser than the pixel
// footprint of the nearest view (0.2 mm for the rig's 300 mm range and 1150 px focal length).
// Limits on the model's size (docs/formats.md, "Limits"): 1,000,000 beams hold 256 MB of intervals;
// 0.25 mm beams in the 120 mm cube need 460,800 beams and 110.6 M cells.
inline constexpr double kMaxBeams = 1'000'000;
inline constexpr double kMaxCells = 128'000'000;

// Throws InputError naming "workspace / beam size" when the layout is over kMaxBeams or kMaxCells.
BeamModel make_beam_model(const Workspace& ws, double beam_size, double lattice_step = 0.2);

struct BeamData {
  static constexpr int kMaxIntervals = 16;
  // Beam b's intervals are intervals[b * slots * 2 ...], count[b] of them in use. A model being
  // carved has room for kMaxIntervals a beam; a finished one (compacted()) only for the most any
  // beam holds: at 0.25 mm beams 95% of them are empty and the 16 slots took 118 MB a copy.
  int slots = kMaxIntervals;
  std::vector<double, HugePageAllocator<double>> intervals;  // (nbeam x slots x 2), mm along the axis
  std::vector<int> count;         // (nbeam), intervals in use
  int overflowed = 0;             // beam carvings skipped: they needed more than kMaxIntervals

  explicit BeamData(const BeamModel& m);
  const double* of(int b) const { return &intervals[size_t(b) * size_t(slots) * 2]; }
  double* of(int b) { return &intervals[size_t(b) * size_t(slots) * 2]; }
  bool contains(int b, double s) const;
  int non_empty() const;
  // The same intervals with `slots` the most any beam holds (at least 1), the unused ends zero.
  BeamData compacted() const;
  // The same intervals with room for kMaxIntervals a beam again: what carving needs.
  BeamData with_room() const;
  // Throws std::logic_error naming `who` unless there is room for kMaxIntervals a beam: a carve
  // may split a beam's interval, and a compacted copy has no room to split into.
  void require_room(const char* who) const;

 private:
  BeamData(const BeamData& from, int slots);
};

// How a view carves: crossing each beam with the silhouette's boundary (kernels/contour_carve.hpp:
// exact for the boundary given, which lies between pixel centres where the grey levels put it,
// engine/silhouette/silhouette_boundary.hpp; the default), or testing the beam's lattice of points
// against the mask, refined by bisection (the paper's way, and what --paper uses). Fed the mask's
// pixel squares, the contour carve agrees with the lattice at every lattice point of the bundled
// captures (tests/engine/contour_carve_test.cpp); given the sub-pixel boundary it is as exact as the
// silhouette allows rather than as the lattice step allows, and faster (docs/results.md, "The carve").
enum class CarveMethod { Lattice, Contour };

// The one place that says which carve runs by default: the library's settings, the cycle's model
// choice and the program's --carve all start from it.
inline constexpr CarveMethod kDefaultCarve = CarveMethod::Contour;

// "lattice" or "contour": the names --carve takes and model.json prints.
constexpr const char* carve_method_name(CarveMethod m) { return m == CarveMethod::Contour ? "contour" : "lattice"; }

struct CarveSettings {
  CarveMethod method = kDefaultCarve;
  double refine_tol = 0.02;     // mm, bisection bracket (lattice)
  bool single_interval = false; // paper mode
  double min_depth = 1.0;       // mm in front of the camera
  // The kernel variant: the run-time choice (BEAMGRASP_KERNELS forces one); all give identical beams.
  const kernels::KernelSet* kernels = &kernels::active_kernels();
  // Skip lattice points whose answer a distance field makes certain (kernels/carve_skip.hpp):
  // identical beams from 10-15x fewer projections, but its probes are scalar: on the bundled
  // captures at 2 mm it is slower than the dense AVX-512 test (17-23 ms against 14-16 ms for the
  // nine views), so it is off until its probes are vectorised too.
  bool skip = false;
};

// Carves every beam that still holds material: carve(line, IntervalList in, IntervalBuffer& out)
// returns a kernel status (kernels/carve.hpp). Fixed blocks of beams on every core; each beam is carved alone, so threads cannot
// change the result. A beam the kernel cannot hold (too many pieces) is left as it was (material
// kept) and counted in d.overflowed.
template <class CarveBeam>
void carve_every_beam(const BeamModel& m, BeamData& d, CarveBeam carve) {
  d.require_room("carve_every_beam");
  tbb::parallel_for(tbb::blocked_range<int>(0, m.beam_count(), 256), [&](const tbb::blocked_range<int>& r) {
    double out[2 * BeamData::kMaxIntervals];
    int overflow = 0;
    for (int b = r.begin(); b < r.end(); ++b) {
      if (d.count[b] == 0) continue;
      kernels::IntervalBuffer carved{out, BeamData::kMaxIntervals};
      if (carve(m.line(b), kernels::IntervalList{d.of(b), d.count[b]}, carved) != kernels::kCarveOk) {
        ++overflow;
        continue;
      }
      std::copy(out, out + 2 * carved.count, d.of(b));
      d.count[b] = carved.count;
    }
    if (overflow) __atomic_add_fetch(&d.overflowed, overflow, __ATOMIC_RELAXED);
  });
}

kernels::SilhouetteView kernel_view(const CameraModel& cam, const Pose& camera_from_world,
                                        const cv::Mat& mask, OutsideImage outside);

// Carves every beam against one view (threads over beams; the result does not depend on them).
// With `field` (the view mask's skip field) and s.skip, the skipping kernel runs instead of the
// dense lattice test.
void carve_view(const BeamModel& m, const kernels::SilhouetteView& view, const CarveSettings& s, BeamData& d,
                const kernels::SkipField* field = nullptr);

// Whether a world point lies in the model: inside an interval of both the X beam and the Y beam
// whose cross-sections contain it.
bool model_contains(const BeamModel& m, const BeamData& d, const Eigen::Vector3d& p);

}  // namespace beamgrasp
