#include "engine/carve/beam_volume.hpp"

#include <stdexcept>
#include <string>

#include "base/error.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace beamgrasp {

kernels::BeamLine BeamModel::line(int b) const {
  kernels::BeamLine l{};
  if (b < nx_beams()) {
    const int k = b / ny, j = b % ny;
    l.origin[0] = 0;
    l.origin[1] = y_centre(j);
    l.origin[2] = z_centre(k);
    l.axis = 0;
    l.lattice_origin = lo.x();
  } else {
    const int c = b - nx_beams();
    const int k = c / nx, i = c % nx;
    l.origin[0] = x_centre(i);
    l.origin[1] = 0;
    l.origin[2] = z_centre(k);
    l.axis = 1;
    l.lattice_origin = lo.y();
  }
  l.lattice_step = lattice_step;
  return l;
}

namespace {
std::string g(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}
}  // namespace

BeamModel make_beam_model(const Workspace& ws, double beam_size, double lattice_step) {
  BeamModel m;
  m.beam_size = beam_size;
  m.lattice_step = lattice_step;
  const Eigen::Vector3d size = ws.max - ws.min;
  // Refuse before allocating: the beams hold kMaxIntervals pieces each, and the mesh and the laser
  // carve walk the cells. Counted in double so that a kilometre workspace cannot overflow an int.
  const Eigen::Vector3d cells = (size / beam_size).array().floor().max(1.0);
  const double beams = cells.z() * (cells.x() + cells.y());
  const double grid = cells.x() * cells.y() * cells.z();
  if (!(beams <= kMaxBeams) || !(grid <= kMaxCells))
    throw InputError("workspace / beam size",
                     "a " + g(size.maxCoeff()) + " mm workspace in " + g(beam_size) + " mm beams needs " + g(beams) +
                         " beams and " + g(grid) + " cells, over the limit of " + g(kMaxBeams) + " beams and " +
                         g(kMaxCells) + " cells (use a larger beam size or a smaller workspace)");
  m.nx = std::max(1, int(std::floor(size.x() / beam_size + 1e-9)));
  m.ny = std::max(1, int(std::floor(size.y() / beam_size + 1e-9)));
  m.nz = std::max(1, int(std::floor(size.z() / beam_size + 1e-9)));
  const Eigen::Vector3d used(m.nx * beam_size, m.ny * beam_size, m.nz * beam_size);
  m.lo = ws.min + 0.5 * (size - used);
  m.hi = m.lo + used;
  m.lo.z() = ws.min.z();  // the beams stand on the table
  m.hi.z() = m.lo.z() + used.z();
  return m;
}

BeamData::BeamData(const BeamModel& m)
    : intervals(size_t(m.beam_count()) * kMaxIntervals * 2, 0.0), count(m.beam_count(), 1) {
  for (int b = 0; b < m.beam_count(); ++b) {
    of(b)[0] = m.axis_lo(b);
    of(b)[1] = m.axis_hi(b);
  }
}

BeamData::BeamData(const BeamData& from, int slots_wanted)
    : slots(slots_wanted), intervals(from.count.size() * size_t(slots_wanted) * 2, 0.0), count(from.count),
      overflowed(from.overflowed) {
  for (size_t b = 0; b < count.size(); ++b) std::copy_n(from.of(int(b)), 2 * count[b], of(int(b)));
}

BeamData BeamData::compacted() const {
  const int most = count.empty() ? 1 : std::max(1, *std::max_element(count.begin(), count.end()));
  return BeamData(*this, most);
}

BeamData BeamData::with_room() const { return BeamData(*this, kMaxIntervals); }

void BeamData::require_room(const char* who) const {
  if (slots < kMaxIntervals)
    throw std::logic_error(std::string(who) + ": the beam data was compacted (" + std::to_string(slots) +
                           " slots a beam); carve a with_room() copy");
}

bool BeamData::contains(int b, double s) const {
  const double* iv = of(b);
  for (int i = 0; i < count[b]; ++i)
    if (s >= iv[2 * i] && s <= iv[2 * i + 1]) return true;
  return false;
}

int BeamData::non_empty() const {
  int n = 0;
  for (int c : count) n += c > 0;
  return n;
}

kernels::SilhouetteView kernel_view(const CameraModel& cam, const Pose& camera_from_world, const cv::Mat& mask,
                                        OutsideImage outside) {
  kernels::SilhouetteView v{};
  v.camera = projection_camera(cam, camera_from_world);
  v.mask = mask.ptr<uint8_t>(0);
  v.stride = int(mask.step[0]);
  v.outside_keep = outside == OutsideImage::Keep ? 1 : 0;
  v.min_depth = 1.0;
  return v;
}

void carve_view(const BeamModel& m, const kernels::SilhouetteView& view_in, const CarveSettings& s, BeamData& d,
                const kernels::SkipField* field) {
  const bool skipping = s.skip && field != nullptr;
  kernels::SilhouetteView view = view_in;
  view.min_depth = s.min_depth;
  const kernels::CarveRefine refine{s.refine_tol, s.single_interval};
  carve_every_beam(m, d, [&](const kernels::BeamLine& line, kernels::IntervalList in, kernels::IntervalBuffer& out) {
    return skipping ? kernels::carve_beam_skipping(view, *field, line, in, refine, out, s.kernels->lattice_test)
                    : kernels::carve_beam_with(s.kernels->lattice_test, view, line, in, refine, out);
  });
}

bool model_contains(const BeamModel& m, const BeamData& d, const Eigen::Vector3d& p) {
  const int i = int(std::floor((p.x() - m.lo.x()) / m.beam_size));
  const int j = int(std::floor((p.y() - m.lo.y()) / m.beam_size));
  const int k = int(std::floor((p.z() - m.lo.z()) / m.beam_size));
  if (i < 0 || j < 0 || k < 0 || i >= m.nx || j >= m.ny || k >= m.nz) return false;
  return d.contains(k * m.ny + j, p.x()) && d.contains(m.nx_beams() + k * m.nx + i, p.y());
}

}  // namespace beamgrasp
