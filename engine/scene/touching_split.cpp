#include "engine/scene/touching_split.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Eigenvalues>
#include <spdlog/spdlog.h>

#include "engine/core/raycast.hpp"
#include "engine/core/union_find.hpp"
#include "engine/model/model_mesh.hpp"
#include "engine/scene/footprint_neck.hpp"

namespace beamgrasp {

namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

// The object's top (world z, mm) over the beams' cells [i0, i0 + w) x [j0, j0 + h): its mesh cast
// straight down at each cell's centre; NaN where the ray misses it.
struct HeightMap {
  int i0 = 0, j0 = 0, w = 0, h = 0;
  std::vector<double> top;
  int at(int i, int j) const { return (j - j0) * w + (i - i0); }
  bool inside(int i, int j) const { return i >= i0 && j >= j0 && i < i0 + w && j < j0 + h; }
  bool has(int c) const { return !std::isnan(top[size_t(c)]); }
};

HeightMap height_map(const TriangleMesh& object, const BeamModel& beams) {
  Eigen::Vector3d lo, hi;
  HeightMap m;
  if (!mesh_bounds(object, lo, hi)) return m;
  const double bs = beams.beam_size;
  const auto cell = [&](double v, double origin, int n) { return std::clamp(int(std::floor((v - origin) / bs)), 0, n - 1); };
  m.i0 = cell(lo.x(), beams.lo.x(), beams.nx);
  m.j0 = cell(lo.y(), beams.lo.y(), beams.ny);
  m.w = cell(hi.x(), beams.lo.x(), beams.nx) - m.i0 + 1;
  m.h = cell(hi.y(), beams.lo.y(), beams.ny) - m.j0 + 1;
  m.top.assign(size_t(m.w) * size_t(m.h), kNone);
  RayScene rays;
  rays.add_mesh(object, 0);
  rays.commit();
  const Eigen::Vector3d down(0, 0, -1);
  for (int j = m.j0; j < m.j0 + m.h; ++j)
    for (int i = m.i0; i < m.i0 + m.w; ++i) {
      const Eigen::Vector3d from(beams.x_centre(i), beams.y_centre(j), hi.z() + 10.0);
      const RayHit hit = rays.intersect(from, down);
      if (hit.hit) m.top[size_t(m.at(i, j))] = from.z() - hit.t;
    }
  return m;
}

// Cells' 4-neighbours to the right and above (each pair once).
template <class F>
void each_contact(const HeightMap& m, F&& f) {
  for (int j = m.j0; j < m.j0 + m.h; ++j)
    for (int i = m.i0; i < m.i0 + m.w; ++i) {
      const int a = m.at(i, j);
      if (!m.has(a)) continue;
      if (m.inside(i + 1, j) && m.has(m.at(i + 1, j))) f(a, m.at(i + 1, j), i, j, i + 1, j);
      if (m.inside(i, j + 1) && m.has(m.at(i, j + 1))) f(a, m.at(i, j + 1), i, j, i, j + 1);
    }
}

// The heights the top stands at: the most common height (cells within step / 2 of it counted),
// then the most common of the cells further than `step` from every level found, and so on while
// such a level holds at least min_cells cells. Levels are thus at least `step` apart.
std::vector<double> top_levels(const HeightMap& m, double step, int min_cells) {
  std::vector<double> h;
  for (int c = 0; c < int(m.top.size()); ++c)
    if (m.has(c)) h.push_back(m.top[size_t(c)]);
  std::sort(h.begin(), h.end());
  std::vector<double> levels;
  std::vector<char> taken(h.size(), 0);
  for (;;) {
    // The densest window of width step among the cells not yet near a level (two pointers).
    int best = 0;
    double at = 0;
    for (size_t a = 0, b = 0; a < h.size(); ++a) {
      if (taken[a]) continue;
      b = std::max(b, a);
      while (b < h.size() && h[b] - h[a] <= step / 2) ++b;
      int k = 0;
      for (size_t c = a; c < b; ++c) k += !taken[c];
      if (k > best) best = k, at = 0.5 * (h[a] + h[b - 1]);
    }
    if (best < min_cells) break;
    levels.push_back(at);
    for (size_t c = 0; c < h.size(); ++c)
      if (std::abs(h[c] - at) < step) taken[c] = 1;
  }
  return levels;
}

// Regions: each cell labelled by the level it stands nearest (top_levels), then connected cells
// of one level; a label per cell (-1 where the map has no object), 0 .. count - 1. Cells between
// two levels (a bevel, the hull's excess beside a taller part) go to the nearer, so a ramp
// between two tops cannot join them as a chain of small rises would.
std::vector<int> level_regions(const HeightMap& m, const std::vector<double>& levels, int& count) {
  const int n = int(m.top.size());
  std::vector<int> level(size_t(n), -1);
  for (int c = 0; c < n; ++c) {
    if (!m.has(c)) continue;
    double best = 1e30;
    for (size_t l = 0; l < levels.size(); ++l)
      if (const double d = std::abs(m.top[size_t(c)] - levels[l]); d < best) best = d, level[size_t(c)] = int(l);
  }
  UnionFind u(n);
  each_contact(m, [&](int a, int b, int, int, int, int) {
    if (level[size_t(a)] == level[size_t(b)]) u.join(a, b);
  });
  std::vector<int> label(size_t(n), -1);
  std::map<int, int> of_root;
  for (int c = 0; c < n; ++c)
    if (m.has(c)) label[size_t(c)] = of_root.try_emplace(u.find(c), int(of_root.size())).first->second;
  count = int(of_root.size());
  return label;
}

// Merges every region under min_cells into the neighbour it shares most contacts with (the
// smallest first); one that touches none is dropped (-1). Labels renumbered 0 .. count - 1.
void merge_small_regions(const HeightMap& m, std::vector<int>& label, int& count, int min_cells) {
  for (;;) {
    std::vector<int> cells(size_t(count), 0);
    for (int l : label)
      if (l >= 0) ++cells[size_t(l)];
    int smallest = -1;
    for (int r = 0; r < count; ++r)
      if (cells[size_t(r)] > 0 && cells[size_t(r)] < min_cells && (smallest < 0 || cells[size_t(r)] < cells[size_t(smallest)]))
        smallest = r;
    int alive = 0;
    for (int c : cells) alive += c > 0;
    if (smallest < 0 || alive < 2) break;
    std::map<int, int> shared;
    each_contact(m, [&](int a, int b, int, int, int, int) {
      const int la = label[size_t(a)], lb = label[size_t(b)];
      if (la == smallest && lb != smallest && lb >= 0) ++shared[lb];
      if (lb == smallest && la != smallest && la >= 0) ++shared[la];
    });
    int into = -1, most = 0;
    for (const auto& [r, k] : shared)
      if (k > most) into = r, most = k;
    for (int& l : label)
      if (l == smallest) l = into;
  }
  std::map<int, int> renumber;
  for (int& l : label)
    if (l >= 0) l = renumber.try_emplace(l, int(renumber.size())).first->second;
  count = int(renumber.size());
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The intervals of `solid`'s beam b that lie over cells labelled `group`, added to `out`: beam
// b runs along x at row j (along y at column i when `along_y`), and crosses the cells it does.
void copy_over_group(const BeamModel& beams, const BeamData& solid, int b, bool along_y, int row,
                     const HeightMap& m, const std::vector<int>& group_of_cell, int group, BeamData& out) {
  const double bs = beams.beam_size;
  const double origin = along_y ? beams.lo.y() : beams.lo.x();
  const double* iv = solid.of(b);
  double* dst = out.of(b);
  int& count = out.count[size_t(b)];
  const auto group_at = [&](int s) {
    const int i = along_y ? row : s, j = along_y ? s : row;
    return m.inside(i, j) ? group_of_cell[size_t(m.at(i, j))] : -1;
  };
  for (int k = 0; k < solid.count[size_t(b)]; ++k) {
    const double s0 = iv[2 * k], s1 = iv[2 * k + 1];
    const int first = int(std::floor((s0 - origin) / bs)), last = int(std::floor((s1 - origin) / bs));
    for (int s = first; s <= last; ++s) {
      if (group_at(s) != group) continue;
      int e = s;
      while (e + 1 <= last && group_at(e + 1) == group) ++e;
      const double a = std::max(s0, origin + s * bs), z = std::min(s1, origin + (e + 1) * bs);
      if (z > a && count < out.slots) {
        dst[2 * count] = a;
        dst[2 * count + 1] = z;
        ++count;
      }
      s = e;
    }
  }
}

// The cells' groups where the top steps between parts along a neck (the first rule in the
// header), -1 off the object; nothing when no contact qualifies. Fills split's step figures.
std::optional<std::vector<int>> groups_at_height_step(const HeightMap& m, const BeamModel& beams,
                                                      const TouchSplitSettings& s, TouchSplit& split) {
  const double bs = beams.beam_size;
  int count = 0;
  const int min_cells = std::max(1, int(std::ceil(s.min_part_area_mm2 / (bs * bs))));
  const std::vector<double> levels = top_levels(m, s.min_step_mm, min_cells);
  spdlog::debug("touching split: the top stands at {} levels{}", levels.size(),
                levels.empty() ? "" : fmt::format(" ({:.1f} mm highest)", levels.front()));
  if (levels.size() < 2) return std::nullopt;
  std::vector<int> label = level_regions(m, levels, count);
  merge_small_regions(m, label, count, min_cells);
  spdlog::debug("touching split: {} levels, {} regions", levels.size(), count);
  if (count < 2) return std::nullopt;
  // Each pair of regions' contacts: the cells on either side and the height step across.
  struct Contact {
    std::vector<double> steps;
    std::vector<Eigen::Vector2d> middles;
    std::vector<bool> across_x;  // the two cells side by side in x: the edge between them runs along y
  };
  std::map<std::pair<int, int>, Contact> contacts;
  each_contact(m, [&](int a, int b, int ia, int ja, int ib, int jb) {
    int la = label[size_t(a)], lb = label[size_t(b)];
    if (la < 0 || lb < 0 || la == lb) return;
    Contact& c = contacts[{std::min(la, lb), std::max(la, lb)}];
    c.steps.push_back(std::abs(m.top[size_t(a)] - m.top[size_t(b)]));
    c.middles.emplace_back(0.5 * (beams.x_centre(ia) + beams.x_centre(ib)), 0.5 * (beams.y_centre(ja) + beams.y_centre(jb)));
    c.across_x.push_back(ia != ib);
  });
  std::vector<std::vector<Eigen::Vector2d>> cells_of{size_t(count)};
  for (int j = m.j0; j < m.j0 + m.h; ++j)
    for (int i = m.i0; i < m.i0 + m.w; ++i)
      if (const int l = label[size_t(m.at(i, j))]; l >= 0) cells_of[size_t(l)].emplace_back(beams.x_centre(i), beams.y_centre(j));
  UnionFind joined(count);
  split.step_mm = std::numeric_limits<double>::infinity();
  for (const auto& [pair, c] : contacts) {
    // The contact's direction: the principal axis of its edges' middles.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : c.middles) mean += p;
    mean /= double(c.middles.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& p : c.middles) cov += (p - mean) * (p - mean).transpose();
    const Eigen::Vector2d along = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors().col(1);
    double wider = 0;
    for (const int r : {pair.first, pair.second}) {
      double lo = 1e30, hi = -1e30;
      for (const auto& p : cells_of[size_t(r)]) {
        lo = std::min(lo, p.dot(along));
        hi = std::max(hi, p.dot(along));
      }
      wider = std::max(wider, hi - lo + bs);
    }
    // The contact's length: its cell edges projected on its direction. Counting the edges would
    // take a contact at 45 degrees to the grid, a staircase, as 1.41 times its length.
    double length = 0;
    for (const bool along_y : c.across_x) length += bs * std::abs(along_y ? along.y() : along.x());
    const double step = median_of(c.steps);
    const double ratio = length / wider;
    spdlog::debug("touching split: regions {} and {} ({} and {} cells): the top steps {:.1f} mm along a {:.1f} mm "
                  "contact, {:.2f} of the wider side's {:.1f} mm",
                  pair.first, pair.second, cells_of[size_t(pair.first)].size(), cells_of[size_t(pair.second)].size(), step,
                  length, ratio, wider);
    if (step >= s.min_step_mm && ratio <= s.max_neck_ratio) {
      split.step_mm = std::min(split.step_mm, step);
      split.contact_mm = std::max(split.contact_mm, length);
      split.neck_ratio = std::max(split.neck_ratio, ratio);
    } else {
      joined.join(pair.first, pair.second);
    }
  }
  // Regions with no contact between them are pieces separate_objects joined across a gap (a part
  // modelled in pieces): each set of them that touches nothing else goes with the region nearest
  // it, so that only a qualifying contact ever splits.
  UnionFind touching(count);
  for (const auto& [pair, c] : contacts) touching.join(pair.first, pair.second);
  std::vector<Eigen::Vector2d> centre(size_t(count), Eigen::Vector2d::Zero());
  std::map<int, int> cells_in_set;
  for (int r = 0; r < count; ++r) {
    for (const auto& p : cells_of[size_t(r)]) centre[size_t(r)] += p;
    centre[size_t(r)] /= double(std::max<size_t>(1, cells_of[size_t(r)].size()));
    cells_in_set[touching.find(r)] += int(cells_of[size_t(r)].size());
  }
  int largest_set = -1;
  for (const auto& [root, cells] : cells_in_set)
    if (largest_set < 0 || cells > cells_in_set[largest_set]) largest_set = root;
  for (int r = 0; r < count; ++r) {
    if (touching.find(r) == largest_set) continue;
    int nearest = -1;
    for (int q = 0; q < count; ++q)
      if (touching.find(q) != touching.find(r) &&
          (nearest < 0 || (centre[size_t(q)] - centre[size_t(r)]).norm() < (centre[size_t(nearest)] - centre[size_t(r)]).norm()))
        nearest = q;
    if (nearest >= 0) joined.join(r, nearest);
  }
  std::map<int, int> group_of_root;
  std::vector<int> group_of_region(static_cast<size_t>(count));
  for (int r = 0; r < count; ++r)
    group_of_region[size_t(r)] = group_of_root.try_emplace(joined.find(r), int(group_of_root.size())).first->second;
  if (group_of_root.size() < 2) return std::nullopt;
  std::vector<int> group_of_cell(label.size(), -1);
  for (size_t c = 0; c < label.size(); ++c)
    if (label[c] >= 0) group_of_cell[c] = group_of_region[size_t(label[c])];
  return group_of_cell;
}

// Each group's part: the solid's beams over its cells, meshed on their own (empty parts left out).
std::vector<TriangleMesh> parts_of_groups(const HeightMap& m, const BeamModel& beams, const BeamData& solid,
                                          const std::vector<int>& group_of_cell) {
  const int groups = group_of_cell.empty() ? 0 : *std::max_element(group_of_cell.begin(), group_of_cell.end()) + 1;
  std::vector<TriangleMesh> parts;
  for (int g = 0; g < groups; ++g) {
    BeamData part(beams);  // every beam whole: emptied, then given the group's intervals
    std::fill(part.count.begin(), part.count.end(), 0);
    for (int k = 0; k < beams.nz; ++k) {
      for (int j = m.j0; j < m.j0 + m.h; ++j)
        copy_over_group(beams, solid, k * beams.ny + j, false, j, m, group_of_cell, g, part);
      for (int i = m.i0; i < m.i0 + m.w; ++i)
        copy_over_group(beams, solid, beams.nx_beams() + k * beams.nx + i, true, i, m, group_of_cell, g, part);
    }
    TriangleMesh mesh = extract_model_mesh(beams, part);
    if (!mesh.triangles.empty()) parts.push_back(std::move(mesh));
  }
  return parts;
}

}  // namespace

std::optional<TouchSplit> split_touching(const TriangleMesh& object, const BeamModel& beams, const BeamData& solid,
                                         const TouchSplitSettings& s) {
  if (!s.enabled) return std::nullopt;
  const HeightMap m = height_map(object, beams);
  if (m.top.empty()) return std::nullopt;
  TouchSplit split;
  std::optional<std::vector<int>> groups = groups_at_height_step(m, beams, s, split);
  if (groups) {
    split.rule = TouchSplit::Rule::HeightStep;
  } else {
    std::vector<unsigned char> footprint(m.top.size());
    for (int c = 0; c < int(m.top.size()); ++c) footprint[size_t(c)] = m.has(c) ? 1 : 0;
    if (std::optional<NeckCut> cut = cut_at_necks(footprint, m.w, m.h, beams.beam_size, s.neck)) {
      spdlog::debug("touching split: the footprint narrows to {:.1f} mm between parts {:.1f} mm or more across",
                    2 * cut->saddle_mm, 2 * cut->lower_peak_mm);
      split = {};
      split.rule = TouchSplit::Rule::Neck;
      split.neck_mm = 2 * cut->saddle_mm;
      split.part_width_mm = 2 * cut->lower_peak_mm;
      groups = std::move(cut->part_of_cell);
    }
  }
  if (!groups) return std::nullopt;
  split.parts = parts_of_groups(m, beams, solid, *groups);
  if (split.parts.size() < 2) return std::nullopt;
  return split;
}

}  // namespace beamgrasp
