#include "kernels/contour_carve.hpp"

#include <cmath>

namespace beamgrasp::kernels {

void segment_side_test_ref(const ContourPencil& p, const double n[3], const int* cand, int count,
                           unsigned char* crosses) {
  for (int k = 0; k < count; ++k) {
    const int e = cand[k];
    const double f0 = n[0] * p.x0[e] + n[1] * p.y0[e] + n[2];
    const double f1 = n[0] * p.x1[e] + n[1] * p.y1[e] + n[2];
    crosses[k] = (f0 > 0.0) != (f1 > 0.0);
  }
}

void pencil_angles_ref(const double e1[3], const double e2[3], const double* x, const double* y, int n, double* angle,
                       unsigned char* degenerate) {
  for (int i = 0; i < n; ++i) {
    const double a = x[i] * e1[0] + y[i] * e1[1] + e1[2];
    const double b = x[i] * e2[0] + y[i] * e2[1] + e2[2];
    degenerate[i] = !((a < 0 ? -a : a) + (b < 0 ? -b : b) > 1e-12);
    angle[i] = pencil_angle(a, b);
  }
}

int carve_beam_contour_ref(const ContourPencil& pencil, const BeamLine& beam, const double* in, int n_in,
                           int single_interval, double* out, int max_out, int* n_out) {
  return carve_beam_contour_with(segment_side_test_ref, pencil, beam, in, n_in, single_interval, out, max_out, n_out);
}

namespace {

constexpr double kFar = 1e300;  // stands for an unbounded end of a view interval

// The crossings found so far, sorted as they come (a beam meets a handful of segments).
struct Crossings {
  static constexpr int kMax = 1024;
  double s[kMax];
  int n = 0;
  bool overflow = false;
  void add(double v) {
    if (n == kMax) {
      overflow = true;
      return;
    }
    int i = n++;
    for (; i > 0 && s[i - 1] > v; --i) s[i] = s[i - 1];
    s[i] = v;
  }
};

// Tests candidate segments cand[0 .. count) and adds the crossings in the beam's front half.
void add_crossings(SegmentSideTest test, const ContourPencil& p, const double n[3], const double w[3], double ww,
                   double base_along, const int* cand, int count, Crossings& c) {
  constexpr int kChunk = 64;
  unsigned char flags[kChunk];
  for (int first = 0; first < count; first += kChunk) {
    const int m = count - first < kChunk ? count - first : kChunk;
    test(p, n, cand + first, m, flags);
    for (int k = 0; k < m; ++k) {
      if (!flags[k]) continue;
      const int e = cand[first + k];
      const double f0 = n[0] * p.x0[e] + n[1] * p.y0[e] + n[2];
      const double f1 = n[0] * p.x1[e] + n[1] * p.y1[e] + n[2];
      const double t = f0 / (f0 - f1);
      const double qx = p.x0[e] + t * (p.x1[e] - p.x0[e]);
      const double qy = p.y0[e] + t * (p.y1[e] - p.y0[e]);
      const double qw = qx * w[0] + qy * w[1] + w[2];
      if (!(qw > 0.0)) continue;  // the plane's other half: the line behind the camera
      const double depth = ww / qw;
      c.add(depth * (qx * p.d[0] + qy * p.d[1] + p.d[2]) - base_along);
    }
  }
}

// Closes the narrowest gaps of n sorted disjoint intervals until at most max remain (ties: the
// leftmost first); returns the count.
int close_narrowest_gaps(double* iv, int n, int max) {
  if (max < 1) return 0;
  while (n > max) {
    int best = 0;
    for (int k = 1; k + 1 < n; ++k)
      if (iv[2 * k + 2] - iv[2 * k + 1] < iv[2 * best + 2] - iv[2 * best + 1]) best = k;
    iv[2 * best + 1] = iv[2 * best + 3];  // interval best absorbs best + 1
    for (int k = best + 1; k + 1 < n; ++k) {
      iv[2 * k] = iv[2 * k + 2];
      iv[2 * k + 1] = iv[2 * k + 3];
    }
    --n;
  }
  return n;
}

// Every segment of the pencil, each once (the bins may list a segment in several).
void add_all_crossings(SegmentSideTest test, const ContourPencil& p, const double n[3], const double w[3], double ww,
                       double base_along, Crossings& c) {
  constexpr int kChunk = 64;
  int ids[kChunk];
  for (int first = 0; first < p.segments; first += kChunk) {
    const int m = p.segments - first < kChunk ? p.segments - first : kChunk;
    for (int k = 0; k < m; ++k) ids[k] = first + k;
    add_crossings(test, p, n, w, ww, base_along, ids, m, c);
  }
}

// The beam runs through the camera centre: it is seen as its vanishing point alone, inside when a
// half-line from there (the one across e1) crosses the boundary an odd number of times.
int carve_through_centre(SegmentSideTest test, const ContourPencil& p, const double* b, const double* in, int n_in,
                         double* out, int max_out, int* n_out) {
  const double* d = p.d;
  const double* e = p.e1;
  const double n1[3] = {e[1] * d[2] - e[2] * d[1], e[2] * d[0] - e[0] * d[2], e[0] * d[1] - e[1] * d[0]};
  Crossings probe;
  add_all_crossings(test, p, n1, e, 1.0, 0.0, probe);
  bool inside = (p.infinity_inside != 0) != ((probe.n & 1) != 0);
  if (probe.overflow) return kCarveTooManyIntervals;
  double lo = -kFar, hi = kFar;
  if (d[2] > 0.0) lo = (p.min_depth - b[2]) / d[2];
  else if (d[2] < 0.0) hi = (p.min_depth - b[2]) / d[2];
  else inside = false;
  const double view_iv[2] = {lo, hi};
  const int m = intersect_intervals(in, n_in, view_iv, inside && lo < hi ? 1 : 0, out, max_out);
  if (m < 0) return kCarveTooManyIntervals;
  *n_out = m;
  return kCarveOk;
}

// The paper's single interval: the view's intervals within the current span [in[0], in[last]]
// joined from the first inside point to the last, in view_iv[0..1]. Returns the count (0 or 1).
int one_interval_within(const double* in, int n_in, double* view_iv, int nv) {
  const double span_lo = in[0], span_hi = in[2 * n_in - 1];
  double first = kFar, last = -kFar;
  for (int k = 0; k < nv; ++k) {
    const double lo = view_iv[2 * k] > span_lo ? view_iv[2 * k] : span_lo;
    const double hi = view_iv[2 * k + 1] < span_hi ? view_iv[2 * k + 1] : span_hi;
    if (!(lo < hi)) continue;
    if (lo < first) first = lo;
    if (hi > last) last = hi;
  }
  if (!(first < last)) return 0;
  view_iv[0] = first;
  view_iv[1] = last;
  return 1;
}

}  // namespace

int carve_beam_contour_with(SegmentSideTest test, const ContourPencil& p, const BeamLine& beam, const double* in,
                            int n_in, int single_interval, double* out, int max_out, int* n_out) {
  *n_out = 0;
  if (n_in == 0) return kCarveOk;
  const BeamInCamera line = beam_in_camera(p.camera, beam);
  const double* b = line.base;
  const double* d = p.d;
  // 1. The beam's half-plane: w across d, n its plane's normal.
  const double base_along = b[0] * d[0] + b[1] * d[1] + b[2] * d[2];
  const double w[3] = {b[0] - base_along * d[0], b[1] - base_along * d[1], b[2] - base_along * d[2]};
  const double ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const double n[3] = {b[1] * d[2] - b[2] * d[1], b[2] * d[0] - b[0] * d[2], b[0] * d[1] - b[1] * d[0]};
  // 2. Its crossings with the candidate segments, as axis coordinates s.
  Crossings c;
  if (!(ww > 1e-18)) return carve_through_centre(test, p, b, in, n_in, out, max_out, n_out);
  {
    const double a = w[0] * p.e1[0] + w[1] * p.e1[1] + w[2] * p.e1[2];
    const double bb = w[0] * p.e2[0] + w[1] * p.e2[1] + w[2] * p.e2[2];
    const double bin = std::floor((pencil_angle(a, bb) - p.angle_lo) * p.angle_scale);
    if (bin >= 0.0 && bin < static_cast<double>(p.bins)) {
      const int i = static_cast<int>(bin);
      add_crossings(test, p, n, w, ww, base_along, p.bin_segment + p.bin_first[i], p.bin_first[i + 1] - p.bin_first[i], c);
    }
    add_crossings(test, p, n, w, ww, base_along, p.always, p.always_count, c);
  }
  if (c.overflow) return kCarveTooManyIntervals;
  // 3. The front half: depth = base_z + s d_z > min_depth, an s-range [front_lo, front_hi].
  double front_lo = -kFar, front_hi = kFar;
  if (d[2] > 0.0) front_lo = (p.min_depth - b[2]) / d[2];
  else if (d[2] < 0.0) front_hi = (p.min_depth - b[2]) / d[2];
  else if (!(b[2] > p.min_depth)) front_hi = -kFar;
  // 4. The states: infinity_inside where the projection leaves for infinity (the front half's
  // depth-0 end), toggled by each crossing. With d_z < 0 that end is the high one, so the state
  // below every crossing is infinity_inside toggled once per crossing.
  bool inside = p.infinity_inside != 0;
  if (d[2] < 0.0 && (c.n & 1)) inside = !inside;
  constexpr int kMaxView = Crossings::kMax / 2 + 1;
  double view_iv[2 * kMaxView];
  int nv = 0;
  double open = -kFar;
  auto close = [&](double hi) {
    const double lo = open > front_lo ? open : front_lo;
    const double top = hi < front_hi ? hi : front_hi;
    if (!(lo < top)) return true;
    if (nv == kMaxView) return false;
    view_iv[2 * nv] = lo;
    view_iv[2 * nv + 1] = top;
    ++nv;
    return true;
  };
  for (int k = 0; k < c.n; ++k) {
    if (inside) {
      if (!close(c.s[k])) return kCarveTooManyIntervals;
    } else {
      open = c.s[k];
    }
    inside = !inside;
  }
  if (inside && !close(kFar)) return kCarveTooManyIntervals;
  // 5. Paper mode: one interval from the first inside point of the current span to the last.
  if (single_interval && nv > 0) nv = one_interval_within(in, n_in, view_iv, nv);
  // 6. Intersect with the current intervals. A beam grazing a pixel staircase can meet more pieces
  // than the caller holds: the narrowest gaps are then closed (material kept, as a hull must).
  double joined[2 * (kMaxView + 64)];
  const int cap = n_in + nv < kMaxView + 64 ? n_in + nv : kMaxView + 64;
  int m = intersect_intervals(in, n_in, view_iv, nv, joined, cap);
  if (m < 0) return kCarveTooManyIntervals;
  if (m > max_out) m = close_narrowest_gaps(joined, m, max_out);
  for (int k = 0; k < 2 * m; ++k) out[k] = joined[k];
  *n_out = m;
  return kCarveOk;
}

}  // namespace beamgrasp::kernels
