#include "engine/laser_carve.hpp"

#include <algorithm>
#include <limits>
#include <numbers>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "kernels/lattice_runs.hpp"

namespace beamgrasp {

namespace {

// The x range, per band of z, of the segments from a point to c: the plain walk over the bands it
// crosses (the specification of add_fan_to_bands, and its path for segments not rising to c).
void add_segment_to_bands(const Eigen::Vector3d& a, const Eigen::Vector3d& c, double z0, double cell, int nz,
                          Eigen::Vector2d* range) {
  const double zlo = std::max(std::min(a.z(), c.z()), z0);
  const double zhi = std::min(std::max(a.z(), c.z()), z0 + nz * cell);
  if (zlo > zhi) return;
  const double dz = c.z() - a.z();
  auto x_at = [&](double z) { return std::abs(dz) < 1e-9 ? a.x() : a.x() + std::clamp((z - a.z()) / dz, 0.0, 1.0) * (c.x() - a.x()); };
  for (int iz = int(std::floor((zlo - z0) / cell)); iz < nz; ++iz) {
    const double blo = z0 + iz * cell, bhi = blo + cell;
    if (blo > zhi) break;
    double x0 = x_at(std::max(blo, zlo)), x1 = x_at(std::min(bhi, zhi));
    if (std::abs(dz) < 1e-9) {
      x0 = std::min(a.x(), c.x());
      x1 = std::max(a.x(), c.x());
    }
    Eigen::Vector2d& r = range[iz];
    r[0] = std::min({r[0], x0, x1});
    r[1] = std::max({r[1], x0, x1});
  }
}

// The same for a fan of segments from every point up to one apex c (a camera centre or the light's
// origin), in O(points + bands) instead of O(points x bands): every segment is the line
// x(z) = c.x + (z - c.z) k through the apex, so over the segments already below a band's floor the
// extreme x at any height z < c.z comes from the largest and smallest slope k; a segment starting
// inside a band adds its own start and its x at the band's top.
void add_fan_to_bands(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& c, double z0, double cell,
                      int nz, Eigen::Vector2d* range) {
  const double grid_top = z0 + nz * cell;
  // Points by the band whose (floor, top] holds them; below the grid: band -1 (below every floor).
  std::vector<std::vector<std::pair<double, double>>> starting(size_t(nz) + 1);  // (x, slope k), index iz + 1
  for (const Eigen::Vector3d& a : points) {
    if (c.z() - a.z() < 1e-6) {  // not rising to the apex (or nearly level): walk it
      add_segment_to_bands(a, c, z0, cell, nz, range);
      continue;
    }
    if (a.z() > grid_top) continue;
    const double k = (c.x() - a.x()) / (c.z() - a.z());
    const int iz = a.z() <= z0 ? -1 : std::min(nz - 1, int(std::ceil((a.z() - z0) / cell)) - 1);
    starting[size_t(iz + 1)].emplace_back(a.x(), k);
  }
  double kmin = 1e300, kmax = -1e300;
  auto absorb = [&](int iz) {
    for (const auto& [x, k] : starting[size_t(iz + 1)]) {
      kmin = std::min(kmin, k);
      kmax = std::max(kmax, k);
    }
  };
  absorb(-1);
  for (int iz = 0; iz < nz; ++iz) {
    const double blo = z0 + iz * cell;
    if (blo > c.z()) break;
    const double top = std::min({blo + cell, c.z(), grid_top});
    Eigen::Vector2d& r = range[iz];
    if (kmin <= kmax) {  // segments crossing the floor: x at the floor and at the top, extreme slopes
      for (double z : {blo, top}) {
        const double below = z - c.z();  // <= 0
        r[0] = std::min(r[0], c.x() + below * kmax);
        r[1] = std::max(r[1], c.x() + below * kmin);
      }
    }
    for (const auto& [x, k] : starting[size_t(iz + 1)]) {
      const double xt = c.x() + (top - c.z()) * k;
      r[0] = std::min({r[0], x, xt});
      r[1] = std::max({r[1], x, xt});
    }
    absorb(iz);
  }
}

}  // namespace

LaserEvidence gather_laser_evidence(const Capture& capture, const LaserSurface& lit) {
  LaserEvidence ev;
  if (!capture.laser) return ev;
  const Laser& laser = *capture.laser;
  for (const View& f : laser.frames) {
    const CameraModel& cam = capture.camera_of(f);
    LaserEvidence::Frame fr;
    fr.camera = projection_camera(cam, f.camera_from_world);
    const Pose world_from_camera = rigid_inverse(f.camera_from_world);
    fr.centre = world_from_camera.topRightCorner<3, 1>();
    fr.column_first.assign(size_t(cam.width) + 1, 0);
    fr.has_light = laser.origin_in_camera.has_value();
    if (fr.has_light) {
      fr.light_origin = transform_point(world_from_camera, *laser.origin_in_camera);
      fr.plane_normal = rotate_vector(world_from_camera, laser.plane_in_camera.head<3>());
      fr.plane_d = -fr.plane_normal.dot(fr.light_origin);
      // In-plane axes: e2 along the plane's steepest descent (down from the origin), e1 across.
      Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
      down -= down.dot(fr.plane_normal) * fr.plane_normal;
      fr.e2 = down.norm() > 1e-6 ? down.normalized() : fr.plane_normal.unitOrthogonal();
      fr.e1 = fr.e2.cross(fr.plane_normal);
    }
    ev.frames.push_back(std::move(fr));
  }
  // Each frame's points, surface then table, each in list order: the order every per-frame step
  // below takes them in, so the frames are prepared on every core with the same result.
  std::vector<std::vector<const LaserPoint*>> of_frame(ev.frames.size());
  for (const auto* points : {&lit.surface, &lit.table})
    for (const LaserPoint& p : *points) of_frame[size_t(p.frame)].push_back(&p);
  tbb::parallel_for(size_t(0), ev.frames.size(), [&](size_t f) {
    LaserEvidence::Frame& fr = ev.frames[f];
    // Each column's peaks in the order the points come, by counting sort.
    auto column_of = [&](const LaserPoint& p) {
      const int col = int(std::lround(p.u));
      return col < 0 || col + 1 >= int(fr.column_first.size()) ? -1 : col;
    };
    for (const LaserPoint* p : of_frame[f])
      if (const int col = column_of(*p); col >= 0) ++fr.column_first[size_t(col) + 1];
    for (size_t x = 1; x < fr.column_first.size(); ++x) fr.column_first[x] += fr.column_first[x - 1];
    fr.peaks.resize(size_t(fr.column_first.back()));
    std::vector<int> fill(fr.column_first.begin(), fr.column_first.end() - 1);
    for (const LaserPoint* p : of_frame[f]) {
      const int col = column_of(*p);
      if (col < 0) continue;
      fr.peaks[size_t(fill[size_t(col)]++)] = {p->v, float((p->world - p->camera_centre).norm()), p->v_first, p->v_last};
      if (fr.has_light) {
        const Eigen::Vector3d q = p->world - fr.light_origin;
        fr.profile.emplace_back(std::atan2(q.dot(fr.e1), q.dot(fr.e2)), q.norm());
      }
    }
    std::sort(fr.profile.begin(), fr.profile.end(), [](const auto& a, const auto& b) { return a.x() < b.x(); });
  });
  // The sweep's neighbouring sheets: consecutive frames with light whose planes are parallel (to
  // 0.5 degree) and that both lit something.
  for (size_t f = 0; f + 1 < ev.frames.size(); ++f) {
    LaserEvidence::Frame &a = ev.frames[f], &b = ev.frames[f + 1];
    if (!a.has_light || !b.has_light || a.profile.size() < 2 || b.profile.size() < 2) continue;
    if (a.plane_normal.dot(b.plane_normal) < std::cos(0.5 * std::numbers::pi / 180.0)) continue;
    a.next_sheet = int(f + 1);
    b.previous_sheet = int(f);
  }
  // Culling grid over x and z: every segment from a camera centre (or the light's origin) to a lit
  // point marks the cells it passes through.
  double xmin = 1e30, xmax = -1e30, zmax = -1e30;
  for (const auto* points : {&lit.surface, &lit.table})
    for (const LaserPoint& p : *points) {
      const LaserEvidence::Frame& fr = ev.frames[size_t(p.frame)];
      for (const Eigen::Vector3d& q : {p.world, fr.centre, fr.has_light ? fr.light_origin : p.world}) {
        xmin = std::min(xmin, q.x());
        xmax = std::max(xmax, q.x());
        zmax = std::max(zmax, q.z());
      }
    }
  if (xmin > xmax) return ev;
  ev.x0 = xmin - 2.0;
  ev.nx = int(std::ceil((xmax + 2.0 - ev.x0) / ev.cell_mm)) + 1;
  // Points above the workspace are never tested: the grid stops at its top.
  zmax = std::min(zmax, capture.workspace.max.z());
  ev.nz = int(std::ceil((zmax + 2.0 - ev.z0) / ev.cell_mm)) + 1;
  ev.cell_frames.assign(size_t(ev.nx) * ev.nz, {});
  // Per frame and band, the x range its segments span (min / max only: cheap, and a superset).
  std::vector<Eigen::Vector2d> range(ev.frames.size() * size_t(ev.nz), Eigen::Vector2d(1e30, -1e30));
  tbb::parallel_for(size_t(0), ev.frames.size(), [&](size_t f) {
    const LaserEvidence::Frame& fr = ev.frames[f];
    std::vector<Eigen::Vector3d> points;
    points.reserve(of_frame[f].size());
    for (const LaserPoint* p : of_frame[f]) points.push_back(p->world);
    Eigen::Vector2d* bands = &range[f * size_t(ev.nz)];
    add_fan_to_bands(points, fr.centre, ev.z0, ev.cell_mm, ev.nz, bands);
    if (fr.has_light) add_fan_to_bands(points, fr.light_origin, ev.z0, ev.cell_mm, ev.nz, bands);
  });
  // Each cell lists the frames whose range (plus 1 mm for the pixels around each ray) covers it.
  // A band at a time (on every core), its frames in ascending order: each list comes out sorted.
  tbb::parallel_for(0, ev.nz, [&](int iz) {
    for (size_t f = 0; f < ev.frames.size(); ++f) {
      const Eigen::Vector2d& r = range[f * ev.nz + iz];
      if (r[0] > r[1]) continue;
      const int i0 = std::max(0, int(std::floor((r[0] - 1.0 - ev.x0) / ev.cell_mm)));
      const int i1 = std::min(ev.nx - 1, int(std::floor((r[1] + 1.0 - ev.x0) / ev.cell_mm)));
      for (int ix = i0; ix <= i1; ++ix) ev.cell_frames[size_t(iz) * ev.nx + ix].push_back(int(f));
    }
  });
  return ev;
}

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

// Points of one beam that share a culling cell (so one frame list): the beam's origin with its
// axis coordinate replaced by at[k], k < count. skip[k] marks points that need no test.
struct CellPoints {
  const double* origin = nullptr;
  int axis = 0;
  const double* at = nullptr;
  int count = 0;
  const unsigned char* skip = nullptr;
};
// Room for one frame's projections of the points (count each), reused frame after frame.
struct ProjectionScratch {
  double *u, *v, *range;
  unsigned char* front;
};

// Which of the points some frame proves empty.
// Inputs:  e, s     the laser's evidence and the proofs' settings
//          frames   the frames whose segments pass the points' culling cell
//          project  the active variant's projection (the reference's values)
//          points   the points
// Outputs: proven   proven[k] = 1 where a frame proves point k empty
// Each frame projects all the points at once, then the proofs run point by point: the same
// answers as laser_proves_empty point by point.
void cell_proves_empty(const LaserEvidence& e, const LaserCarveSettings& s, const std::vector<int>& frames,
                       kernels::ProjectAlongAxis project, const CellPoints& points, const ProjectionScratch& scratch,
                       unsigned char* proven) {
  const int n = points.count;
  int open = 0;
  for (int k = 0; k < n; ++k) {
    proven[k] = 0;
    open += !points.skip[k];
  }
  for (int f : frames) {
    if (open == 0) return;
    const LaserEvidence::Frame& fr = e.frames[size_t(f)];
    project(fr.camera, points.origin, points.axis, points.at, n, 1.0, scratch.u, scratch.v, scratch.range, scratch.front);
    const bool light = fr.has_light && fr.profile.size() >= 2;
    // The gap before this sheet is the previous frame's gap after it: when the cell lists that
    // frame too (the list is sorted), it was tested there with the same answer.
    const int before = fr.previous_sheet;
    const bool before_tested = before >= 0 && std::binary_search(frames.begin(), frames.end(), before);
    for (int k = 0; k < n; ++k) {
      if (points.skip[k] || proven[k]) continue;
      bool empty = scratch.front[k] && sight_proves_empty(fr, s, scratch.u[k], scratch.v[k], scratch.range[k]);
      if (!empty && light) {
        Eigen::Vector3d p(points.origin[0], points.origin[1], points.origin[2]);
        p[points.axis] = points.at[k];
        // light_proves_empty's first test, here: most points are off the sheet.
        if (std::abs(fr.plane_normal.dot(p) + fr.plane_d) <= s.sheet_half_width) empty = light_proves_empty(fr, s, p);
        if (!empty)
          empty = between_sheets_proves_empty(e, s, f, p) || (!before_tested && between_sheets_proves_empty(e, s, before, p));
      }
      if (empty) {
        proven[k] = 1;
        --open;
      }
    }
  }
}

// Refines a boundary between a kept coordinate and an empty one; returns the kept side's bound
// (the laser proves space empty, so an end stays where no proof reached).
double refine(const LaserEvidence& e, const LaserCarveSettings& s, const kernels::BeamLine& l, double kept,
              double empty) {
  kernels::bisect_boundary(kept, empty, s.refine_tol, [&](double mid) {
    Eigen::Vector3d p(l.origin[0], l.origin[1], l.origin[2]);
    p[l.axis] = mid;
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

long LaserEvidence::cell_of(const Eigen::Vector3d& p) const {
  const int ix = int(std::floor((p.x() - x0) / cell_mm)), iz = int(std::floor((p.z() - z0) / cell_mm));
  if (ix < 0 || iz < 0 || ix >= nx || iz >= nz) return -1;
  return long(iz) * nx + ix;
}

bool laser_proves_empty(const LaserEvidence& e, const LaserCarveSettings& s, const Eigen::Vector3d& p) {
  const long cell = e.cell_of(p);
  if (cell < 0) return false;  // no segment passes here
  for (int f : e.cell_frames[size_t(cell)])
    if (frame_proves_empty(e, f, s, p)) return true;
  return false;
}

int laser_carve(const BeamModel& m, const LaserEvidence& e, const LaserCarveSettings& s, BeamData& d) {
  if (e.frames.empty()) return 0;
  const kernels::ProjectAlongAxis project = s.kernels->project_along_axis;
  std::vector<int> changed(m.beam_count(), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, m.beam_count(), 64), [&](const tbb::blocked_range<int>& r) {
    double kept[2 * 64], out[2 * BeamData::kMaxIntervals];
    std::vector<double> sc, u, v, range;
    std::vector<unsigned char> skip, proven, front;
    std::vector<long> cell;
    for (int b = r.begin(); b < r.end(); ++b) {
      if (d.count[b] == 0) continue;
      const kernels::BeamLine l = m.line(b);
      const double* in = d.of(b);
      const long i_lo = long(std::floor((in[0] - l.lattice_origin) / l.lattice_step));
      const long i_hi = long(std::ceil((in[2 * d.count[b] - 1] - l.lattice_origin) / l.lattice_step));
      // The proofs at every lattice point of the span, a culling cell's run of points at a time.
      // Only points inside the current intervals need the test; the rest are carved already.
      const size_t np = size_t(i_hi - i_lo + 1);
      for (auto* buf : {&sc, &u, &v, &range}) buf->resize(np);
      for (auto* buf : {&skip, &proven, &front}) buf->resize(np);
      for (size_t k = 0; k < np; ++k) {
        sc[k] = l.lattice_origin + double(i_lo + long(k)) * l.lattice_step;
        skip[k] = !d.contains(b, sc[k]);
        proven[k] = 0;
      }
      cell.resize(np);
      for (size_t k = 0; k < np; ++k) {
        Eigen::Vector3d p(l.origin[0], l.origin[1], l.origin[2]);
        p[l.axis] = sc[k];
        cell[k] = e.cell_of(p);
      }
      for (size_t a = 0, z; a < np; a = z) {
        for (z = a + 1; z < np && cell[z] == cell[a];) ++z;
        if (cell[a] < 0) continue;  // no segment passes here
        cell_proves_empty(e, s, e.cell_frames[size_t(cell[a])], project,
                          CellPoints{l.origin, l.axis, &sc[a], int(z - a), &skip[a]},
                          ProjectionScratch{&u[a], &v[a], &range[a], &front[a]}, &proven[a]);
      }
      // The kept runs, each end refined where it meets a proven point inside the span; the span's
      // own ends stay (the intervals are intersected with the beam's below).
      kernels::RunList runs(kept, 64);
      bool prev_kept = false;
      double start = 0;
      for (long i = i_lo; i <= i_hi + 1; ++i) {
        const double sc = l.lattice_origin + double(i) * l.lattice_step;
        const bool is_kept = i <= i_hi && (skip[size_t(i - i_lo)] || !proven[size_t(i - i_lo)]);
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

}  // namespace beamgrasp
