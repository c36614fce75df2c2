#include "engine/laser/combine.hpp"

#include <cmath>
#include <limits>

namespace beamgrasp {

HeightMap laser_height_map(const BeamModel& m, const LaserSurface& laser, bool dilate) {
  HeightMap h;
  h.nx = m.nx;
  h.ny = m.ny;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> raw(size_t(m.nx) * m.ny, nan);
  auto put = [&](const Eigen::Vector3d& p, float z) {
    const int i = int(std::floor((p.x() - m.lo.x()) / m.beam_size));
    const int j = int(std::floor((p.y() - m.lo.y()) / m.beam_size));
    if (i < 0 || j < 0 || i >= m.nx || j >= m.ny) return;
    float& cell = raw[size_t(j) * m.nx + i];
    if (std::isnan(cell) || z > cell) cell = z;
  };
  for (const auto& p : laser.table) put(p.world, 0.0f);
  for (const auto& p : laser.surface) put(p.world, float(p.world.z()));
  if (!dilate) {
    h.height = std::move(raw);
    return h;
  }
  h.height.assign(raw.size(), nan);
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i < m.nx; ++i) {
      if (std::isnan(raw[size_t(j) * m.nx + i])) continue;
      float best = raw[size_t(j) * m.nx + i];
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int a = i + di, b = j + dj;
          if (a < 0 || b < 0 || a >= m.nx || b >= m.ny) continue;
          const float v = raw[size_t(b) * m.nx + a];
          if (!std::isnan(v) && v > best) best = v;
        }
      h.height[size_t(j) * m.nx + i] = best;
    }
  return h;
}

int cookie_cut(const BeamModel& m, const HeightMap& h, const CombineSettings& s, BeamData& d) {
  d.require_room("cookie_cut");
  int changed = 0;
  double cut[2 * BeamData::kMaxIntervals], out[2 * BeamData::kMaxIntervals];
  for (int b = 0; b < m.beam_count(); ++b) {
    if (d.count[b] == 0) continue;
    const bool along_x = b < m.nx_beams();
    const int k = along_x ? b / m.ny : (b - m.nx_beams()) / m.nx;
    const int fixed = along_x ? b % m.ny : (b - m.nx_beams()) % m.nx;  // j for X beams, i for Y beams
    const double z = m.z_centre(k);
    const int cells = along_x ? m.nx : m.ny;
    // The kept set along the beam: cells with no data, or whose height reaches the beam.
    int n = 0;
    bool open = false;
    for (int c = 0; c < cells; ++c) {
      const float hc = along_x ? h.at(c, fixed) : h.at(fixed, c);
      const bool keep = std::isnan(hc) || z <= double(hc) + s.margin;
      const double a = (along_x ? m.lo.x() : m.lo.y()) + c * m.beam_size;
      if (keep && !open) {
        cut[2 * n] = a;
        open = true;
      } else if (!keep && open) {
        cut[2 * n + 1] = a;
        ++n;
        open = false;
      }
      if (n == BeamData::kMaxIntervals) break;
    }
    if (open && n < BeamData::kMaxIntervals) {
      cut[2 * n + 1] = along_x ? m.hi.x() : m.hi.y();
      ++n;
    }
    if (s.single_interval && n > 1) {
      cut[1] = cut[2 * n - 1];
      n = 1;
    }
    const int r = kernels::intersect_intervals(d.of(b), d.count[b], cut, n, out, BeamData::kMaxIntervals);
    const int nr = r < 0 ? BeamData::kMaxIntervals : r;
    if (nr != d.count[b] || !std::equal(out, out + 2 * nr, d.of(b))) ++changed;
    std::copy(out, out + 2 * nr, d.of(b));
    d.count[b] = nr;
  }
  return changed;
}

}  // namespace beamgrasp
