#include "kernels/carve.hpp"

#include <cmath>
#include <cstring>

namespace beamgrasp::kernels {

namespace {

// Bisection between an inside coordinate and an outside one; returns the final outside bound.
double refine(const SilhouetteView& view, const BeamInCamera& line, double inside_s, double outside_s, double tol) {
  while (std::fabs(outside_s - inside_s) > tol) {
    const double mid = 0.5 * (inside_s + outside_s);
    if (point_inside_view_at(view, line, mid)) inside_s = mid;
    else outside_s = mid;
  }
  return outside_s;
}

}  // namespace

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

int carve_beam_ref(const SilhouetteView& view, const BeamLine& beam, const double* in, int n_in, double tol,
                   int single_interval, double* out, int max_out, int* n_out) {
  return carve_beam_with(lattice_test_ref, view, beam, in, n_in, tol, single_interval, out, max_out, n_out);
}

int carve_beam_with(LatticeTest test, const SilhouetteView& view, const BeamLine& beam, const double* in, int n_in,
                    double tol, int single_interval, double* out, int max_out, int* n_out) {
  *n_out = 0;
  if (n_in == 0) return kCarveOk;
  // The view's own intervals over the span of the current ones, on the beam's lattice.
  constexpr int kMaxView = 64;
  double view_iv[2 * kMaxView];
  int nv = 0;
  int status = kCarveOk;
  const double step = beam.lattice_step;
  // 1. The lattice indices bracketing the current span.
  const long i_lo = static_cast<long>(std::floor((in[0] - beam.lattice_origin) / step));
  const long i_hi = static_cast<long>(std::ceil((in[2 * n_in - 1] - beam.lattice_origin) / step));
  const BeamInCamera line = beam_in_camera(view.camera, beam);
  bool prev_in = false;
  double run_start = 0.0;
  double first_in = 0.0, last_in = 0.0;
  bool any_in = false;
  // A run opens at inside lattice point i (refined against i - 1) or closes at outside point i
  // (refined between i - 1 and i).
  auto transition = [&](long i) {
    const double s = beam.lattice_origin + static_cast<double>(i) * step;
    if (!prev_in) {
      run_start = refine(view, line, s, s - step, tol);
      if (!any_in) first_in = run_start;
      any_in = true;
    } else {
      const double s_prev = beam.lattice_origin + static_cast<double>(i - 1) * step;
      const double run_end = refine(view, line, s_prev, s, tol);
      last_in = run_end;
      if (!single_interval) {
        if (nv == kMaxView) status = kCarveTooManyIntervals;
        else {
          view_iv[2 * nv] = run_start;
          view_iv[2 * nv + 1] = run_end;
          ++nv;
        }
      }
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
  if (single_interval && any_in) {
    view_iv[0] = first_in;
    view_iv[1] = last_in;
    nv = 1;
  }
  // 4. Intersect with the current intervals.
  const int n = intersect_intervals(in, n_in, view_iv, nv, out, max_out);
  if (n < 0) {
    *n_out = max_out;
    return kCarveTooManyIntervals;
  }
  *n_out = n;
  return status;
}

}  // namespace beamgrasp::kernels
