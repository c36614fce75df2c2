#include "engine/scene/footprint_neck.hpp"

#include <algorithm>
#include <map>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "engine/core/union_find.hpp"

namespace beamgrasp {

namespace {

// The footprint with a cell of border round it and its holes filled (8-bit, 1 inside).
cv::Mat filled_footprint(const std::vector<unsigned char>& footprint, int w, int h) {
  cv::Mat m(h + 2, w + 2, CV_8U, cv::Scalar(0));
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) m.at<unsigned char>(j + 1, i + 1) = footprint[size_t(j) * size_t(w) + size_t(i)] ? 1 : 0;
  cv::Mat outside = m.clone();
  cv::floodFill(outside, cv::Point(0, 0), cv::Scalar(2), nullptr, 0, 0, 4);
  cv::Mat filled = (outside != 2) / 255;
  return filled;
}

template <class F>
void each_neighbour(int c, int stride, int size, F&& f) {
  for (const int d : {-1, 1, -stride, stride})
    if (const int n = c + d; n >= 0 && n < size) f(n);
}

}  // namespace

std::optional<NeckCut> cut_at_necks(const std::vector<unsigned char>& footprint, int w, int h, double cell_mm,
                                    const NeckSettings& s) {
  if (!s.enabled || w < 1 || h < 1) return std::nullopt;
  const cv::Mat filled = filled_footprint(footprint, w, h);
  cv::Mat dist;
  cv::distanceTransform(filled, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const int stride = w + 2, size = stride * (h + 2);
  const auto at = [&](int c) { return double(dist.at<float>(c / stride, c % stride)); };
  const auto inside = [&](int c) { return filled.at<unsigned char>(c / stride, c % stride) != 0; };
  // The inscribed radius, mm, of a distance in cells (an edge cell is 1 cell from the outside).
  const auto radius_mm = [&](double d) { return (d - 0.5) * cell_mm; };
  const auto footprint_cell = [&](int c) {
    const int i = c % stride - 1, j = c / stride - 1;
    return i >= 0 && j >= 0 && i < w && j < h && footprint[size_t(j) * size_t(w) + size_t(i)] != 0;
  };

  // 1. Flood from the peaks down, highest cells first: a cell joins the hill of its highest
  // neighbour already flooded; where two hills meet, they merge unless the saddle is a neck.
  std::vector<int> order;
  for (int c = 0; c < size; ++c)
    if (inside(c)) order.push_back(c);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return at(a) != at(b) ? at(a) > at(b) : a < b; });
  std::vector<int> hill(size_t(size), -1);
  std::vector<double> peak;      // per hill: its highest distance
  std::vector<int> peak_cell;    // and where
  struct Neck {
    double saddle, lower_peak;
    int a, b;                    // the hills either side
  };
  std::vector<Neck> necks;
  UnionFind merged(int(order.size()));
  for (const int c : order) {
    int best = -1;
    double best_d = -1;
    each_neighbour(c, stride, size, [&](int n) {
      if (hill[size_t(n)] >= 0 && at(n) > best_d) best = n, best_d = at(n);
    });
    if (best < 0) {
      hill[size_t(c)] = int(peak.size());
      peak.push_back(at(c));
      peak_cell.push_back(c);
      continue;
    }
    hill[size_t(c)] = merged.find(hill[size_t(best)]);
    each_neighbour(c, stride, size, [&](int n) {
      if (hill[size_t(n)] < 0) return;
      const int a = merged.find(hill[size_t(c)]), b = merged.find(hill[size_t(n)]);
      if (a == b) return;
      const double low = std::min(peak[size_t(a)], peak[size_t(b)]);
      const bool neck = at(c) <= s.max_saddle_ratio * low && radius_mm(low) >= s.min_peak_mm;
      if (neck) {
        necks.push_back({at(c), low, a, b});
        return;
      }
      // The lower hill joins the higher (its peak stays the group's).
      const int hi = peak[size_t(a)] >= peak[size_t(b)] ? a : b, lo = hi == a ? b : a;
      merged.parent[size_t(lo)] = hi;
    });
  }
  // 2. The parts: hills by their group, renumbered; per part its cells (of the footprint itself).
  std::vector<int> part(size_t(size), -1);
  std::map<int, int> part_of_group;
  for (int c = 0; c < size; ++c)
    if (hill[size_t(c)] >= 0) part[size_t(c)] = part_of_group.try_emplace(merged.find(hill[size_t(c)]), int(part_of_group.size())).first->second;
  int parts = int(part_of_group.size());
  if (parts < 2) return std::nullopt;
  // 3. A piece apart from the rest (no cut inside it: one part to itself) is not an object of
  // its own here (separate_objects joined it across a gap): it goes with the nearest other part.
  UnionFind piece(size);
  for (int c = 0; c < size; ++c)
    if (inside(c))
      each_neighbour(c, stride, size, [&](int n) {
        if (inside(n)) piece.join(c, n);
      });
  std::vector<int> piece_of_part(size_t(parts), -1);
  for (int c = 0; c < size; ++c)
    if (part[size_t(c)] >= 0) piece_of_part[size_t(part[size_t(c)])] = piece.find(c);
  std::map<int, int> count_in_piece;
  for (int p = 0; p < parts; ++p) ++count_in_piece[piece_of_part[size_t(p)]];
  std::vector<char> alone(size_t(parts), 0);
  bool any_cut = false;
  for (int p = 0; p < parts; ++p) {
    alone[size_t(p)] = count_in_piece[piece_of_part[size_t(p)]] == 1;
    any_cut = any_cut || !alone[size_t(p)];
  }
  if (!any_cut) return std::nullopt;
  const auto nearest_other = [&](int c, const std::vector<char>& skip) {
    int best = -1;
    long best_d = -1;
    for (int q = 0; q < size; ++q) {
      if (part[size_t(q)] < 0 || skip[size_t(part[size_t(q)])]) continue;
      const long dx = q % stride - c % stride, dy = q / stride - c / stride, d = dx * dx + dy * dy;
      if (best < 0 || d < best_d) best = part[size_t(q)], best_d = d;
    }
    return best;
  };
  {
    std::vector<int> moved = part;
    for (int c = 0; c < size; ++c)
      if (part[size_t(c)] >= 0 && alone[size_t(part[size_t(c)])]) moved[size_t(c)] = nearest_other(c, alone);
    part = std::move(moved);
  }
  // 4. Parts too small to be an object join the part they share most edge with.
  const double cell_area = cell_mm * cell_mm;
  for (;;) {
    std::vector<int> cells(size_t(parts), 0);
    for (int c = 0; c < size; ++c)
      if (part[size_t(c)] >= 0 && footprint_cell(c)) ++cells[size_t(part[size_t(c)])];
    int smallest = -1, alive = 0;
    for (int p = 0; p < parts; ++p) {
      alive += cells[size_t(p)] > 0;
      if (cells[size_t(p)] > 0 && cells[size_t(p)] * cell_area < s.min_part_area_mm2 &&
          (smallest < 0 || cells[size_t(p)] < cells[size_t(smallest)]))
        smallest = p;
    }
    if (alive < 2) return std::nullopt;
    if (smallest < 0) break;
    std::map<int, int> shared;
    for (int c = 0; c < size; ++c)
      if (part[size_t(c)] == smallest)
        each_neighbour(c, stride, size, [&](int n) {
          if (part[size_t(n)] >= 0 && part[size_t(n)] != smallest) ++shared[part[size_t(n)]];
        });
    int into = -1, most = 0;
    for (const auto& [p, k] : shared)
      if (k > most) into = p, most = k;
    for (int& p : part)
      if (p == smallest) p = into;
  }
  NeckCut cut;
  std::map<int, int> renumber;
  cut.part_of_cell.assign(size_t(w) * size_t(h), -1);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const size_t k = size_t(j) * size_t(w) + size_t(i);
      const int p = part[size_t((j + 1) * stride + i + 1)];
      if (footprint[k] && p >= 0) cut.part_of_cell[k] = renumber.try_emplace(p, int(renumber.size())).first->second;
    }
  cut.parts = int(renumber.size());
  if (cut.parts < 2) return std::nullopt;
  // The necks cut: those whose two hills ended in different parts.
  double saddle = 0, lower_peak = 1e30;
  for (const Neck& k : necks)
    if (part[size_t(peak_cell[size_t(k.a)])] != part[size_t(peak_cell[size_t(k.b)])]) {
      saddle = std::max(saddle, k.saddle);
      lower_peak = std::min(lower_peak, k.lower_peak);
    }
  cut.saddle_mm = radius_mm(saddle);
  cut.lower_peak_mm = radius_mm(lower_peak);
  return cut;
}

}  // namespace beamgrasp
