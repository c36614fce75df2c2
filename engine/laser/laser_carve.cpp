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

LaserEvidence empty_laser_evidence(const Capture& capture) {
  LaserEvidence ev;
  ev.frames.resize(capture.laser ? capture.laser->frames.size() : 0);
  // Every lattice point lies in the workspace; the grid's 2 mm more on each side is the margin the
  // data-sized grid had. z0: the table, and 5 mm below it for the lit table points' noise.
  const Workspace& ws = capture.workspace;
  ev.x0 = ws.min.x() - 2.0;
  ev.z0 = std::min(-5.0, ws.min.z() - 2.0);
  ev.nx = int(std::ceil((ws.max.x() + 2.0 - ev.x0) / ev.cell_mm)) + 1;
  ev.nz = int(std::ceil((ws.max.z() + 2.0 - ev.z0) / ev.cell_mm)) + 1;
  return ev;
}

void prepare_laser_frame(const Capture& capture, size_t index, const LaserSurface& points, LaserEvidence& ev) {
  const Laser& laser = *capture.laser;
  const View& f = laser.frames[index];
  const CameraModel& cam = capture.camera_of(f);
  LaserEvidence::Frame& fr = ev.frames[index];
  fr = LaserEvidence::Frame{};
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
  // The frame's points, surface then table, each in list order: the order every step below takes
  // them in.
  std::vector<const LaserPoint*> of_frame;
  of_frame.reserve(points.surface.size() + points.table.size());
  for (const auto* list : {&points.surface, &points.table})
    for (const LaserPoint& p : *list) of_frame.push_back(&p);
  // Each column's peaks in the order the points come, by counting sort.
  auto column_of = [&](const LaserPoint& p) {
    const int col = int(std::lround(p.u));
    return col < 0 || col + 1 >= int(fr.column_first.size()) ? -1 : col;
  };
  for (const LaserPoint* p : of_frame)
    if (const int col = column_of(*p); col >= 0) ++fr.column_first[size_t(col) + 1];
  for (size_t x = 1; x < fr.column_first.size(); ++x) fr.column_first[x] += fr.column_first[x - 1];
  fr.peaks.resize(size_t(fr.column_first.back()));
  std::vector<int> fill(fr.column_first.begin(), fr.column_first.end() - 1);
  for (const LaserPoint* p : of_frame) {
    const int col = column_of(*p);
    if (col < 0) continue;
    fr.peaks[size_t(fill[size_t(col)]++)] = {p->v, float((p->world - p->camera_centre).norm()), p->v_first, p->v_last};
    if (fr.has_light) {
      const Eigen::Vector3d q = p->world - fr.light_origin;
      fr.profile.emplace_back(std::atan2(q.dot(fr.e1), q.dot(fr.e2)), q.norm());
    }
  }
  std::sort(fr.profile.begin(), fr.profile.end(), [](const auto& a, const auto& b) { return a.x() < b.x(); });
  // Per band, the x range its segments span (min / max only: cheap, and a superset): every segment
  // from the camera centre (or the light's origin) to a lit point.
  fr.band_x.assign(size_t(ev.nz), Eigen::Vector2d(1e30, -1e30));
  std::vector<Eigen::Vector3d> world;
  world.reserve(of_frame.size());
  for (const LaserPoint* p : of_frame) world.push_back(p->world);
  add_fan_to_bands(world, fr.centre, ev.z0, ev.cell_mm, ev.nz, fr.band_x.data());
  if (fr.has_light) add_fan_to_bands(world, fr.light_origin, ev.z0, ev.cell_mm, ev.nz, fr.band_x.data());
  fr.prepared = true;
}

void link_laser_sheets(LaserEvidence& ev, size_t index) {
  // The sweep's neighbouring sheets: consecutive frames with light whose planes are parallel (to
  // 0.5 degree) and that both lit something.
  auto link = [&](size_t f) {
    if (f + 1 >= ev.frames.size()) return;
    LaserEvidence::Frame &a = ev.frames[f], &b = ev.frames[f + 1];
    if (!a.prepared || !b.prepared) return;
    if (!a.has_light || !b.has_light || a.profile.size() < 2 || b.profile.size() < 2) return;
    if (a.plane_normal.dot(b.plane_normal) < std::cos(0.5 * std::numbers::pi / 180.0)) return;
    a.next_sheet = int(f + 1);
    b.previous_sheet = int(f);
  };
  if (index > 0) link(index - 1);
  link(index);
}

std::pair<int, int> LaserEvidence::cells_listing(const Frame& f, int iz) const {
  // The frame's range plus 1 mm for the pixels around each ray.
  const Eigen::Vector2d& r = f.band_x[size_t(iz)];
  if (r[0] > r[1]) return {0, -1};
  const double i0 = std::floor((r[0] - 1.0 - x0) / cell_mm), i1 = std::floor((r[1] + 1.0 - x0) / cell_mm);
  return {int(std::clamp(i0, 0.0, double(nx))), int(std::clamp(i1, -1.0, double(nx - 1)))};
}

void index_laser_cells(LaserEvidence& ev) {
  // A band at a time (on every core), its frames in ascending order: each list comes out sorted.
  ev.cell_frames.assign(size_t(ev.nx) * ev.nz, {});
  tbb::parallel_for(0, ev.nz, [&](int iz) {
    for (size_t f = 0; f < ev.frames.size(); ++f) {
      if (!ev.frames[f].prepared) continue;
      const auto [i0, i1] = ev.cells_listing(ev.frames[f], iz);
      for (int ix = i0; ix <= i1; ++ix) ev.cell_frames[size_t(iz) * ev.nx + ix].push_back(int(f));
    }
  });
}

LaserEvidence gather_laser_evidence(const Capture& capture, const LaserSurface& lit) {
  LaserEvidence ev = empty_laser_evidence(capture);
  if (!capture.laser) return ev;
  std::vector<LaserSurface> of_frame(ev.frames.size());
  for (const LaserPoint& p : lit.surface) of_frame[size_t(p.frame)].surface.push_back(p);
  for (const LaserPoint& p : lit.table) of_frame[size_t(p.frame)].table.push_back(p);
  tbb::parallel_for(size_t(0), ev.frames.size(), [&](size_t f) { prepare_laser_frame(capture, f, of_frame[f], ev); });
  for (size_t f = 0; f < ev.frames.size(); ++f) link_laser_sheets(ev, f);
  index_laser_cells(ev);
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

int LaserEvidence::band_of(double z) const {
  const int iz = int(std::floor((z - z0) / cell_mm));
  return iz < 0 || iz >= nz ? -1 : iz;
}

int LaserEvidence::column_of(double x) const {
  const int ix = int(std::floor((x - x0) / cell_mm));
  return ix < 0 || ix >= nx ? -1 : ix;
}

long LaserEvidence::cell_of(const Eigen::Vector3d& p) const {
  const int ix = column_of(p.x()), iz = band_of(p.z());
  if (ix < 0 || iz < 0) return -1;
  return long(iz) * nx + ix;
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

long LaserProofs::prove(const BeamModel& m, const LaserEvidence& e, const LaserCarveSettings& s,
                        const std::vector<int>& added) {
  if (added.empty()) return 0;
  // The pairs of sheets these frames complete, by their first sheet: each pair is tested once, in
  // the batch that brings its second sheet.
  std::vector<int> gaps;
  for (int f : added) {
    const LaserEvidence::Frame& fr = e.frames[size_t(f)];
    if (fr.previous_sheet >= 0) gaps.push_back(fr.previous_sheet);
    if (fr.next_sheet >= 0) gaps.push_back(f);
  }
  std::sort(gaps.begin(), gaps.end());
  gaps.erase(std::unique(gaps.begin(), gaps.end()), gaps.end());
  const kernels::ProjectAlongAxis project = s.kernels->project_along_axis;
  // Per band and frame needed (a band's frames side by side: a beam reads one band): the cells
  // the frame lists, and the x stack's lattice indices whose points lie in them (every x beam
  // shares one lattice, lo.x + i * step; columns as cell_of computes them, and c0 >= 0, c1 < nx,
  // so no point off the grid is listed).
  struct Listing {
    int c0 = 0, c1 = -1;  // cells
    long i0 = 0, i1 = 0;  // x lattice indices [i0, i1)
  };
  std::vector<Listing> listing(e.frames.size() * size_t(e.nz));
  std::vector<int> needed = added;
  for (int a : gaps) needed.insert(needed.end(), {a, e.frames[size_t(a)].next_sheet});
  std::sort(needed.begin(), needed.end());  // each frame's rows filled by one task
  needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
  const kernels::BeamLine x_line = m.line(0);
  const long x_points = long(std::ceil((m.hi.x() - m.lo.x()) / m.lattice_step)) + 2;
  tbb::parallel_for(size_t(0), needed.size(), [&](size_t n) {
    const int f = needed[n];
    for (int iz = 0; iz < e.nz; ++iz) {
      Listing& li = listing[size_t(iz) * e.frames.size() + size_t(f)];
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
  long tests = 0;
  tbb::parallel_for(tbb::blocked_range<int>(0, m.beam_count(), 64), [&](const tbb::blocked_range<int>& r) {
    std::vector<double> sc, u, v, range;
    std::vector<unsigned char> front;
    long block_tests = 0;
    for (int b = r.begin(); b < r.end(); ++b) {
      const Span& sp = spans_[size_t(b)];
      if (sp.count == 0) continue;
      const kernels::BeamLine l = m.line(b);
      const int iz = e.band_of(l.origin[2]);  // both stacks' beams are level: one band
      if (iz < 0) continue;
      unsigned char* state = state_.data() + sp.first;
      const long n = sp.count;
      for (auto* buf : {&sc, &u, &v, &range}) buf->resize(size_t(n));
      front.resize(size_t(n));
      for (long k = 0; k < n; ++k) sc[size_t(k)] = l.lattice_origin + double(sp.i_lo + k) * l.lattice_step;
      const int column = l.axis == 0 ? -1 : e.column_of(l.origin[0]);  // a y beam's one column
      // The span's points [first, second) whose culling cells frame f lists.
      auto points_listed_by = [&](int f) -> std::pair<int, int> {
        const Listing& li = listing[size_t(iz) * e.frames.size() + size_t(f)];
        if (li.c0 > li.c1) return {0, 0};
        if (l.axis != 0) return column >= li.c0 && column <= li.c1 ? std::pair<int, int>{0, int(n)} : std::pair<int, int>{0, 0};
        return {int(std::clamp(li.i0 - sp.i_lo, 0L, n)), int(std::clamp(li.i1 - sp.i_lo, 0L, n))};
      };
      // The lattice point k, built in registers: the same three coordinates as writing sc[k] over
      // the origin's axis coordinate, which stored a double at a run-time index and read the vector
      // back (a store-forwarding stall: a third of the proofs' time).
      auto point = [&](size_t k) {
        return l.axis == 0 ? Eigen::Vector3d(sc[k], l.origin[1], l.origin[2]) : Eigen::Vector3d(l.origin[0], sc[k], l.origin[2]);
      };
      // Each frame's own proofs: its projection of the listed points at once, then the tests.
      for (int f : added) {
        const auto [k0, k1] = points_listed_by(f);
        if (std::find(state + k0, state + k1, kOpen) == state + k1) continue;
        const LaserEvidence::Frame& fr = e.frames[size_t(f)];
        project(fr.camera, l.origin, l.axis, &sc[size_t(k0)], k1 - k0, 1.0, &u[size_t(k0)], &v[size_t(k0)],
                &range[size_t(k0)], &front[size_t(k0)]);
        const bool light = fr.has_light && fr.profile.size() >= 2;
        for (size_t k = size_t(k0); k < size_t(k1); ++k) {
          if (state[k] != kOpen) continue;
          ++block_tests;
          bool empty = front[k] && sight_proves_empty(fr, s, u[k], v[k], range[k]);
          if (!empty && light) {
            const Eigen::Vector3d p = point(k);
            // light_proves_empty's first test, here: most points are off the sheet.
            if (std::abs(fr.plane_normal.dot(p) + fr.plane_d) <= s.sheet_half_width) empty = light_proves_empty(fr, s, p);
          }
          if (empty) state[k] = kProven;
        }
      }
      // Each completed pair of sheets, at the points either sheet lists that lie within the
      // sheet gap of its first plane (the proof needs |da| + |db| <= max_sheet_gap): along the beam
      // that plane's distance is A + B t, so those points are one run, widened by a point each side
      // against rounding. Each is then tested in full.
      for (int a : gaps) {
        const LaserEvidence::Frame& fa = e.frames[size_t(a)];
        const auto ra = points_listed_by(a), rb = points_listed_by(fa.next_sheet);
        int near_lo = 0, near_hi = int(n);
        const double slope = fa.plane_normal[l.axis];
        Eigen::Vector3d o(l.origin[0], l.origin[1], l.origin[2]);
        o[l.axis] = 0;
        const double at0 = fa.plane_normal.dot(o) + fa.plane_d, g = s.max_sheet_gap + 1e-6;
        if (std::abs(slope) > 1e-12) {
          double t0 = (-g - at0) / slope, t1 = (g - at0) / slope;
          if (t0 > t1) std::swap(t0, t1);
          const double k0 = std::floor((t0 - sc[0]) / l.lattice_step) - 1, k1 = std::ceil((t1 - sc[0]) / l.lattice_step) + 2;
          near_lo = int(std::clamp(k0, 0.0, double(n)));
          near_hi = int(std::clamp(k1, 0.0, double(n)));
        } else if (std::abs(at0) > g + 1e-6) {
          near_hi = 0;
        }
        auto test = [&](size_t k) {
          if (state[k] != kOpen) return;
          ++block_tests;
          if (between_sheets_proves_empty(e, s, a, point(k))) state[k] = kProven;
        };
        for (int k = std::max(ra.first, near_lo); k < std::min(ra.second, near_hi); ++k) test(size_t(k));
        for (int k = std::max(rb.first, near_lo); k < std::min(rb.second, near_hi); ++k)
          if (k < ra.first || k >= ra.second) test(size_t(k));
      }
    }
    __atomic_add_fetch(&tests, block_tests, __ATOMIC_RELAXED);
  });
  return tests;
}

int LaserProofs::carve(const BeamModel& m, const LaserEvidence& e, const LaserCarveSettings& s, BeamData& d) const {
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
