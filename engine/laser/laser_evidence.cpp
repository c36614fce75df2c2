#include "engine/laser/laser_evidence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <tbb/parallel_for.h>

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

}  // namespace beamgrasp
