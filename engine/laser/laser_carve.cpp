#include "engine/laser/laser_carve.hpp"

#include <algorithm>
#include <limits>
#include <numbers>
#include <tuple>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "kernels/lattice_runs.hpp"

namespace beamgrasp {

namespace {

// The line-of-sight proof from the point's projection into the frame (u, v px; range: its distance
// from the camera centre), the point already known to lie in front of the camera.
bool sight_proves_empty(const LaserEvidence::Frame& f, const LaserCarveSettings& s, double u, double v, double range) {
  if (!(u > -0.5 && u < f.camera.width - 0.5 && v > -1e6 && v < 1e6)) return false;
  const long x = kernels::nearest_int(u);
  const LaserEvidence::ColumnPeak* begin = f.peaks.data() + f.column_first[size_t(x)];
  const LaserEvidence::ColumnPeak* end = f.peaks.data() + f.column_first[size_t(x) + 1];
  if (begin == end) return false;
  const long row = kernels::nearest_int(v);
  for (const LaserEvidence::ColumnPeak* pk = begin; pk != end; ++pk)
    if (row >= pk->v_first && row <= pk->v_last && std::abs(v - pk->v) <= s.band_px &&
        range < pk->depth - s.margin - s.depth_per_px * std::abs(v - pk->v))
      return true;
  return false;
}

// The lit profile's range at the angle of q (a point of the sheet less the light's origin),
// interpolated between two lit neighbours; NaN where the profile has no such neighbours.
double lit_range(const LaserEvidence::Frame& f, const LaserCarveSettings& s, const Eigen::Vector3d& q) {
  const double angle = std::atan2(q.dot(f.e1), q.dot(f.e2));
  const auto it = std::lower_bound(f.profile.begin(), f.profile.end(), angle,
                                   [](const Eigen::Vector2d& a, double x) { return a.x() < x; });
  if (it == f.profile.begin() || it == f.profile.end()) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d& b = *it;
  const Eigen::Vector2d& a = *(it - 1);
  if (b.x() - a.x() > s.max_angle_gap || std::abs(b.y() - a.y()) > s.max_range_jump)
    return std::numeric_limits<double>::quiet_NaN();
  const double w = b.x() > a.x() ? (angle - a.x()) / (b.x() - a.x()) : 0.0;
  return a.y() + w * (b.y() - a.y());
}

// The light-path proof.
bool light_proves_empty(const LaserEvidence::Frame& f, const LaserCarveSettings& s, const Eigen::Vector3d& p) {
  if (!f.has_light || f.profile.size() < 2) return false;
  if (std::abs(f.plane_normal.dot(p) + f.plane_d) > s.sheet_half_width) return false;
  const Eigen::Vector3d q = p - f.light_origin;
  return q.norm() < lit_range(f, s, q) - s.margin;  // false for NaN
}

// The proof between sheets a and b = a's next (see the header).
bool between_sheets_proves_empty(const LaserEvidence& e, const LaserCarveSettings& s, int a, const Eigen::Vector3d& p) {
  if (a < 0 || e.frames[size_t(a)].next_sheet < 0) return false;
  const LaserEvidence::Frame &fa = e.frames[size_t(a)], &fb = e.frames[size_t(fa.next_sheet)];
  const double da = fa.plane_normal.dot(p) + fa.plane_d, db = fb.plane_normal.dot(p) + fb.plane_d;
  if ((da > 0) == (db > 0) || std::abs(da) + std::abs(db) > s.max_sheet_gap) return false;
  const Eigen::Vector3d qa = p - da * fa.plane_normal - fa.light_origin, qb = p - db * fb.plane_normal - fb.light_origin;
  // Each test as soon as it can fail (a NaN range fails its own): the same answer, one lit_range
  // fewer for most points.
  const double ra = lit_range(fa, s, qa);
  if (!(qa.norm() < ra - s.margin)) return false;
  const double rb = lit_range(fb, s, qb);
  return std::abs(ra - rb) <= s.max_range_jump && qb.norm() < rb - s.margin;
}

// Frame f's share of the between-sheets proof: the gaps on both sides of its sheet (so that a point
// is found through either sheet, whichever its culling cell lists).
bool sheets_around_prove_empty(const LaserEvidence& e, const LaserCarveSettings& s, int f, const Eigen::Vector3d& p) {
  return between_sheets_proves_empty(e, s, f, p) || between_sheets_proves_empty(e, s, e.frames[size_t(f)].previous_sheet, p);
}

// Every proof of frame f, the point projected by the scalar reference.
bool frame_proves_empty(const LaserEvidence& e, int fi, const LaserCarveSettings& s, const Eigen::Vector3d& p) {
  const LaserEvidence::Frame& f = e.frames[size_t(fi)];
  const double origin[3] = {p.x(), p.y(), p.z()};
  double u = 0, v = 0, range = 0;
  unsigned char front = 0;
  kernels::project_along_axis_ref(f.camera, origin, 0, origin, 1, 1.0, &u, &v, &range, &front);
  return (front && sight_proves_empty(f, s, u, v, range)) || light_proves_empty(f, s, p) ||
         sheets_around_prove_empty(e, s, fi, p);
}

// Refines a boundary between a kept coordinate and an empty one; returns the kept side's bound
// (the laser proves space empty, so an end stays where no proof reached).
double refine(const LaserEvidence& e, const LaserCarveSettings& s, const kernels::BeamLine& l, double kept,
              double empty) {
  kernels::bisect_boundary(kept, empty, s.refine_tol, [&](double mid) {
    const Eigen::Vector3d p = l.axis == 0 ? Eigen::Vector3d(mid, l.origin[1], l.origin[2])
                                          : Eigen::Vector3d(l.origin[0], mid, l.origin[2]);
    return !laser_proves_empty(e, s, p);
  });
  return kept;
}

}  // namespace

bool laser_proves_empty_ref(const LaserEvidence& e, const LaserCarveSettings& s, const Eigen::Vector3d& p) {
  for (size_t f = 0; f < e.frames.size(); ++f)
    if (frame_proves_empty(e, int(f), s, p)) return true;
  return false;
}

bool laser_proves_empty(const LaserEvidence& e, const LaserCarveSettings& s, const Eigen::Vector3d& p) {
  const long cell = e.cell_of(p);
  if (cell < 0 || e.cell_frames.empty()) return false;  // no segment passes here
  for (int f : e.cell_frames[size_t(cell)])
    if (frame_proves_empty(e, f, s, p)) return true;
  return false;
}

LaserProofs::LaserProofs(const BeamModel& m, const BeamData& d) : spans_(size_t(m.beam_count())) {
  size_t total = 0;
  for (int b = 0; b < m.beam_count(); ++b) {
    if (d.count[b] == 0) continue;
    const kernels::BeamLine l = m.line(b);
    const double* in = d.of(b);
    Span& sp = spans_[size_t(b)];
    sp.i_lo = long(std::floor((in[0] - l.lattice_origin) / l.lattice_step));
    const long i_hi = long(std::ceil((in[2 * d.count[b] - 1] - l.lattice_origin) / l.lattice_step));
    sp.count = int(i_hi - sp.i_lo + 1);
    sp.first = total;
    total += size_t(sp.count);
  }
  state_.resize(total);
  // Only points inside the intervals need the proofs; the rest are carved already.
  tbb::parallel_for(tbb::blocked_range<int>(0, m.beam_count(), 256), [&](const tbb::blocked_range<int>& r) {
    for (int b = r.begin(); b < r.end(); ++b) {
      const Span& sp = spans_[size_t(b)];
      const kernels::BeamLine l = m.line(b);
      for (int k = 0; k < sp.count; ++k)
        state_[sp.first + size_t(k)] =
            d.contains(b, l.lattice_origin + double(sp.i_lo + k) * l.lattice_step) ? kOpen : kOutside;
    }
  });
}

// Per band and frame needed (a band's frames side by side: a beam reads one band): the cells the
// frame lists, and the x stack's lattice indices whose points lie in them (every x beam shares one
// lattice, lo.x + i * step; columns as cell_of computes them, and c0 >= 0, c1 < nx, so no point
// off the grid is listed).
struct LaserProofs::Listings {
  struct Listing {
    int c0 = 0, c1 = -1;  // cells
    long i0 = 0, i1 = 0;  // x lattice indices [i0, i1)
  };
  std::vector<Listing> of;  // [iz * frames + f]
  size_t frames = 0;
  const Listing& at(int iz, int f) const { return of[size_t(iz) * frames + size_t(f)]; }
};

// One beam's open span while it is proven: its lattice points and their state, and which of them
// each frame's culling cells list.
struct LaserProofs::BeamAtHand {
  kernels::BeamLine line;
  int band = -1;
  int column = -1;           // a y beam's one cell column
  long i_lo = 0, n = 0;
  unsigned char* state = nullptr;
  std::vector<double> sc, u, v, range;
  std::vector<unsigned char> front;
  const Listings* listings = nullptr;

  // The span's points [first, second) whose culling cells frame f lists.
  std::pair<int, int> listed_by(int f) const {
    const Listings::Listing& li = listings->at(band, f);
    if (li.c0 > li.c1) return {0, 0};
    if (line.axis != 0) return column >= li.c0 && column <= li.c1 ? std::pair<int, int>{0, int(n)} : std::pair<int, int>{0, 0};
    return {int(std::clamp(li.i0 - i_lo, 0L, n)), int(std::clamp(li.i1 - i_lo, 0L, n))};
  }
  // The lattice point k, built in registers: the same three coordinates as writing sc[k] over the
  // origin's axis coordinate, which stored a double at a run-time index and read the vector back
  // (a store-forwarding stall: a third of the proofs' time).
  Eigen::Vector3d point(size_t k) const {
    return line.axis == 0 ? Eigen::Vector3d(sc[k], line.origin[1], line.origin[2])
                          : Eigen::Vector3d(line.origin[0], sc[k], line.origin[2]);
  }
};

namespace {

// The pairs of sheets the frames `added` complete, by their first sheet: each pair is tested once,
// in the batch that brings its second sheet.
std::vector<int> sheet_pairs_completed(const LaserEvidence& e, const std::vector<int>& added) {
  std::vector<int> gaps;
  for (int f : added) {
    const LaserEvidence::Frame& fr = e.frames[size_t(f)];
    if (fr.previous_sheet >= 0) gaps.push_back(fr.previous_sheet);
    if (fr.next_sheet >= 0) gaps.push_back(f);
  }
  std::sort(gaps.begin(), gaps.end());
  gaps.erase(std::unique(gaps.begin(), gaps.end()), gaps.end());
  return gaps;
}

}  // namespace

LaserProofs::Listings LaserProofs::list_frames(const BeamModel& m, const LaserEvidence& e, const std::vector<int>& added,
                                               const std::vector<int>& gaps) {
  Listings out;
  out.frames = e.frames.size();
  out.of.resize(e.frames.size() * size_t(e.nz));
  std::vector<int> needed = added;
  for (int a : gaps) needed.insert(needed.end(), {a, e.frames[size_t(a)].next_sheet});
  std::sort(needed.begin(), needed.end());  // each frame's rows filled by one task
  needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
  const kernels::BeamLine x_line = m.line(0);
  const long x_points = long(std::ceil((m.hi.x() - m.lo.x()) / m.lattice_step)) + 2;
  tbb::parallel_for(size_t(0), needed.size(), [&](size_t n) {
    const int f = needed[n];
    for (int iz = 0; iz < e.nz; ++iz) {
      Listings::Listing& li = out.of[size_t(iz) * e.frames.size() + size_t(f)];
      std::tie(li.c0, li.c1) = e.cells_listing(e.frames[size_t(f)], iz);
      if (li.c0 > li.c1) continue;
      auto first_past = [&](int c) {  // the first lattice index whose column exceeds c
        long lo = 0, hi = x_points;
        while (lo < hi) {
          const long mid = (lo + hi) / 2;
          const double x = x_line.lattice_origin + double(mid) * x_line.lattice_step;
          if (int(std::floor((x - e.x0) / e.cell_mm)) <= c) lo = mid + 1;
          else hi = mid;
        }
        return lo;
      };
      li.i0 = first_past(li.c0 - 1);
      li.i1 = first_past(li.c1);
    }
  });
  return out;
}

long LaserProofs::prove_own_frames(BeamAtHand& beam, const LaserEvidence& e, const LaserCarveSettings& s,
                                   const std::vector<int>& added) {
  long tests = 0;
  const kernels::ProjectAlongAxis project = s.kernels->project_along_axis;
  const kernels::BeamLine& l = beam.line;
  unsigned char* state = beam.state;
  // Each frame's projection of the listed points at once, then the tests.
  for (int f : added) {
    const auto [k0, k1] = beam.listed_by(f);
    if (std::find(state + k0, state + k1, kOpen) == state + k1) continue;
    const LaserEvidence::Frame& fr = e.frames[size_t(f)];
    project(fr.camera, l.origin, l.axis, &beam.sc[size_t(k0)], k1 - k0, 1.0, &beam.u[size_t(k0)], &beam.v[size_t(k0)],
            &beam.range[size_t(k0)], &beam.front[size_t(k0)]);
    const bool light = fr.has_light && fr.profile.size() >= 2;
    for (size_t k = size_t(k0); k < size_t(k1); ++k) {
      if (state[k] != kOpen) continue;
      ++tests;
      bool empty = beam.front[k] && sight_proves_empty(fr, s, beam.u[k], beam.v[k], beam.range[k]);
      if (!empty && light) {
        const Eigen::Vector3d p = beam.point(k);
        // light_proves_empty's first test, here: most points are off the sheet.
        if (std::abs(fr.plane_normal.dot(p) + fr.plane_d) <= s.sheet_half_width) empty = light_proves_empty(fr, s, p);
      }
      if (empty) state[k] = kProven;
    }
  }
  return tests;
}

long LaserProofs::prove_sheet_pairs(BeamAtHand& beam, const LaserEvidence& e, const LaserCarveSettings& s,
                                    const std::vector<int>& gaps) {
  long tests = 0;
  const kernels::BeamLine& l = beam.line;
  const int n = int(beam.n);
  // At the points either sheet lists that lie within the sheet gap of its first plane (the proof
  // needs |da| + |db| <= max_sheet_gap): along the beam that plane's distance is A + B t, so those
  // points are one run, widened by a point each side against rounding. Each is then tested in full.
  for (int a : gaps) {
    const LaserEvidence::Frame& fa = e.frames[size_t(a)];
    const auto ra = beam.listed_by(a), rb = beam.listed_by(fa.next_sheet);
    int near_lo = 0, near_hi = n;
    const double slope = fa.plane_normal[l.axis];
    Eigen::Vector3d o(l.origin[0], l.origin[1], l.origin[2]);
    o[l.axis] = 0;
    const double at0 = fa.plane_normal.dot(o) + fa.plane_d, g = s.max_sheet_gap + 1e-6;
    if (std::abs(slope) > 1e-12) {
      double t0 = (-g - at0) / slope, t1 = (g - at0) / slope;
      if (t0 > t1) std::swap(t0, t1);
      const double k0 = std::floor((t0 - beam.sc[0]) / l.lattice_step) - 1,
                   k1 = std::ceil((t1 - beam.sc[0]) / l.lattice_step) + 2;
      near_lo = int(std::clamp(k0, 0.0, double(n)));
      near_hi = int(std::clamp(k1, 0.0, double(n)));
    } else if (std::abs(at0) > g + 1e-6) {
      near_hi = 0;
    }
    auto test = [&](size_t k) {
      if (beam.state[k] != kOpen) return;
      ++tests;
      if (between_sheets_proves_empty(e, s, a, beam.point(k))) beam.state[k] = kProven;
    };
    for (int k = std::max(ra.first, near_lo); k < std::min(ra.second, near_hi); ++k) test(size_t(k));
    for (int k = std::max(rb.first, near_lo); k < std::min(rb.second, near_hi); ++k)
      if (k < ra.first || k >= ra.second) test(size_t(k));
  }
  return tests;
}

long LaserProofs::prove(const BeamModel& m, const LaserEvidence& e, const LaserCarveSettings& s,
                        const std::vector<int>& added) {
  if (added.empty()) return 0;
  const std::vector<int> gaps = sheet_pairs_completed(e, added);
  const Listings listings = list_frames(m, e, added, gaps);
  long tests = 0;
  tbb::parallel_for(tbb::blocked_range<int>(0, m.beam_count(), 64), [&](const tbb::blocked_range<int>& r) {
    BeamAtHand beam;
    beam.listings = &listings;
    long block_tests = 0;
    for (int b = r.begin(); b < r.end(); ++b) {
      const Span& sp = spans_[size_t(b)];
      if (sp.count == 0) continue;
      beam.line = m.line(b);
      beam.band = e.band_of(beam.line.origin[2]);  // both stacks' beams are level: one band
      if (beam.band < 0) continue;
      beam.state = state_.data() + sp.first;
      beam.i_lo = sp.i_lo;
      beam.n = sp.count;
      for (auto* buf : {&beam.sc, &beam.u, &beam.v, &beam.range}) buf->resize(size_t(beam.n));
      beam.front.resize(size_t(beam.n));
      for (long k = 0; k < beam.n; ++k)
        beam.sc[size_t(k)] = beam.line.lattice_origin + double(sp.i_lo + k) * beam.line.lattice_step;
      beam.column = beam.line.axis == 0 ? -1 : e.column_of(beam.line.origin[0]);
      block_tests += prove_own_frames(beam, e, s, added);
      block_tests += prove_sheet_pairs(beam, e, s, gaps);
    }
    __atomic_add_fetch(&tests, block_tests, __ATOMIC_RELAXED);
  });
  return tests;
}

int LaserProofs::carve(const BeamModel& m, const LaserEvidence& e, const LaserCarveSettings& s, BeamData& d) const {
  d.require_room("LaserProofs::carve");
  std::vector<int> changed(m.beam_count(), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, m.beam_count(), 64), [&](const tbb::blocked_range<int>& r) {
    double kept[2 * 64], out[2 * BeamData::kMaxIntervals];
    for (int b = r.begin(); b < r.end(); ++b) {
      const Span& sp = spans_[size_t(b)];
      if (d.count[b] == 0 || sp.count == 0) continue;
      const kernels::BeamLine l = m.line(b);
      const double* in = d.of(b);
      const unsigned char* state = state_.data() + sp.first;
      const long i_lo = sp.i_lo, i_hi = sp.i_lo + sp.count - 1;
      // The kept runs, each end refined where it meets a proven point inside the span; the span's
      // own ends stay (the intervals are intersected with the beam's below).
      kernels::RunList runs(kept, 64);
      bool prev_kept = false;
      double start = 0;
      for (long i = i_lo; i <= i_hi + 1; ++i) {
        const double sc = l.lattice_origin + double(i) * l.lattice_step;
        const bool is_kept = i <= i_hi && state[size_t(i - i_lo)] != kProven;
        if (is_kept && !prev_kept) {
          start = i == i_lo ? sc : refine(e, s, l, sc, sc - l.lattice_step);
        } else if (!is_kept && prev_kept) {
          const double prev = sc - l.lattice_step;
          runs.add(start, i > i_hi ? prev : refine(e, s, l, prev, sc));
        }
        prev_kept = is_kept;
      }
      // Too fragmented to keep every piece: keep the whole span rather than lose material.
      if (runs.overflowed()) runs.span_all();
      const int nr = kernels::intersect_intervals(in, d.count[b], kept, runs.count(), out, BeamData::kMaxIntervals);
      if (nr < 0) continue;  // too many pieces to hold: keep the beam as it was (never lose material)
      const int count = nr;
      if (count != d.count[b] || !std::equal(out, out + 2 * count, in)) changed[b] = 1;
      std::copy(out, out + 2 * count, d.of(b));
      d.count[b] = count;
    }
  });
  int total = 0;
  for (int c : changed) total += c;
  return total;
}

int laser_carve(const BeamModel& m, const LaserEvidence& e, const LaserCarveSettings& s, BeamData& d) {
  if (e.frames.empty()) return 0;
  LaserProofs proofs(m, d);
  std::vector<int> every;
  for (size_t f = 0; f < e.frames.size(); ++f)
    if (e.frames[f].prepared) every.push_back(int(f));
  proofs.prove(m, e, s, every);
  return proofs.carve(m, e, s, d);
}

}  // namespace beamgrasp
