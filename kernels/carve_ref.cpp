#include "kernels/carve.hpp"

#include <cmath>
#include <cstring>

#include "kernels/lattice_runs.hpp"

namespace beamgrasp::kernels {

BeamInCamera beam_in_camera(const ProjectionCamera& cam, const BeamLine& beam) {
  double o[3] = {beam.origin[0], beam.origin[1], beam.origin[2]};
  o[beam.axis] = 0.0;
  BeamInCamera b;
  world_to_camera(cam, o[0], o[1], o[2], b.base);
  for (int j = 0; j < 3; ++j) b.dir[j] = cam.R[3 * j + beam.axis];
  return b;
}

bool point_inside_view_at(const SilhouetteView& view, const BeamInCamera& line, double s) {
  double c[3];
  beam_point_in_camera(line, s, c);
  if (!(c[2] > view.min_depth)) return false;
  double u, v;
  camera_to_pixel(view.camera, c, u, v);
  // Nearest pixel; a projection far off the image (or NaN) must not overflow the integer cast.
  if (!(u > -1e6 && u < 1e6 && v > -1e6 && v < 1e6)) return view.outside_keep != 0;
  const long iu = nearest_int(u), iv = nearest_int(v);  // |u|, |v| < 1e6 here
  if (iu < 0 || iv < 0 || iu >= view.camera.width || iv >= view.camera.height) return view.outside_keep != 0;
  return view.mask[iv * static_cast<long>(view.stride) + iu] != 0;
}

int intersect_intervals(const double* a, int na, const double* b, int nb, double* out, int max_out) {
  int i = 0, j = 0, n = 0;
  while (i < na && j < nb) {
    const double lo = a[2 * i] > b[2 * j] ? a[2 * i] : b[2 * j];
    const double hi = a[2 * i + 1] < b[2 * j + 1] ? a[2 * i + 1] : b[2 * j + 1];
    if (lo < hi) {
      if (n == max_out) return -1;
      out[2 * n] = lo;
      out[2 * n + 1] = hi;
      ++n;
    }
    if (a[2 * i + 1] < b[2 * j + 1]) ++i;
    else ++j;
  }
  return n;
}

void lattice_test_ref(const SilhouetteView& view, const BeamLine& beam, long first, int count, unsigned char* inside) {
  const BeamInCamera line = beam_in_camera(view.camera, beam);
  for (int k = 0; k < count; ++k)
    inside[k] = point_inside_view_at(view, line, beam.lattice_origin + static_cast<double>(first + k) * beam.lattice_step);
}

int carve_beam_ref(const SilhouetteView& view, const BeamLine& beam, IntervalList in, const CarveRefine& refine,
                   IntervalBuffer& out) {
  return carve_beam_with(lattice_test_ref, view, beam, in, refine, out);
}

int carve_beam_with(LatticeTest test, const SilhouetteView& view, const BeamLine& beam, IntervalList in,
                    const CarveRefine& refine, IntervalBuffer& out) {
  out.count = 0;
  if (in.count == 0) return kCarveOk;
  // The view's own intervals over the span of the current ones, on the beam's lattice.
  constexpr int kMaxView = 64;
  double view_iv[2 * kMaxView];
  RunList runs(view_iv, kMaxView);
  const double step = beam.lattice_step;
  // 1. The lattice indices bracketing the current span.
  const long i_lo = static_cast<long>(std::floor((in.ends[0] - beam.lattice_origin) / step));
  const long i_hi = static_cast<long>(std::ceil((in.ends[2 * in.count - 1] - beam.lattice_origin) / step));
  const BeamInCamera line = beam_in_camera(view.camera, beam);
  const auto inside = [&](double s) { return point_inside_view_at(view, line, s); };
  bool prev_in = false;
  double run_start = 0.0;
  // A run opens at inside lattice point i (refined against i - 1) or closes at outside point i
  // (refined between i - 1 and i); each end goes on the bracket's outside bound (step 3).
  auto transition = [&](long i) {
    const double s = beam.lattice_origin + static_cast<double>(i) * step;
    if (!prev_in) {
      double kept = s, carved = s - step;
      bisect_boundary(kept, carved, refine.tol, inside);
      run_start = carved;
    } else {
      double kept = beam.lattice_origin + static_cast<double>(i - 1) * step, carved = s;
      bisect_boundary(kept, carved, refine.tol, inside);
      runs.add(run_start, carved);
    }
    prev_in = !prev_in;
  };
  // 2. The point tests, a chunk of lattice points at a time; within a chunk, memchr finds the next
  // flag that differs from the current state (flags are 0 or 1), so long runs cost no loop.
  constexpr int kChunk = 256;
  unsigned char flags[kChunk];
  for (long chunk_first = i_lo; chunk_first <= i_hi;) {
    const int chunk_count = static_cast<int>(i_hi - chunk_first + 1 < kChunk ? i_hi - chunk_first + 1 : kChunk);
    test(view, beam, chunk_first, chunk_count, flags);
    for (int j = 0; j < chunk_count;) {
      const void* hit = std::memchr(flags + j, prev_in ? 0 : 1, static_cast<size_t>(chunk_count - j));
      if (!hit) break;
      j = static_cast<int>(static_cast<const unsigned char*>(hit) - flags);
      transition(chunk_first + j);
    }
    chunk_first += chunk_count;
  }
  // One lattice point beyond the span closes the last run.
  if (prev_in) transition(i_hi + 1);
  if (refine.single_interval) runs.span_all();
  const int status = !refine.single_interval && runs.overflowed() ? kCarveTooManyIntervals : kCarveOk;
  // 4. Intersect with the current intervals.
  const int n = intersect_intervals(in.ends, in.count, view_iv, runs.count(), out.ends, out.capacity);
  if (n < 0) {
    out.count = out.capacity;
    return kCarveTooManyIntervals;
  }
  out.count = n;
  return status;
}

}  // namespace beamgrasp::kernels
