#include "engine/scene/scene_objects.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "engine/core/raycast.hpp"
#include "engine/core/union_find.hpp"

namespace beamgrasp {

namespace {

// Points of several pieces in cells of one size, to find what lies within a cell's size of a point.
// Each cell knows whether all its points are one piece's: most of a scene's cells are, and the
// searches below skip them without measuring a distance where that cannot change the answer.
class PointGrid {
 public:
  explicit PointGrid(double cell) : cell_(cell) {}
  void add(const Eigen::Vector3d& p, int piece) {
    Cell& c = cells_[key(cell_of(p))];
    c.points.push_back({p, piece});
    c.only = c.only == kEmpty ? piece : c.only == piece ? piece : kMixed;
  }
  // The piece with the nearest point within `r` (<= the cell size) of p, the first of equals in
  // the cells' order; -1 when none is so near. Where every point around p is one piece's, the
  // first point within r settles it.
  int nearest_within(const Eigen::Vector3d& p, double r) const {
    const Cell* around[27];
    int count = 0, only = kEmpty;
    const Eigen::Vector3i c = cell_of(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          around[count++] = &it->second;
          only = only == kEmpty ? it->second.only : only == it->second.only ? only : kMixed;
        }
    if (only >= 0) {
      for (int k = 0; k < count; ++k)
        for (const auto& pq : around[k]->points)
          if ((pq.first - p).norm() <= r) return only;
      return -1;
    }
    int best = -1;
    double best_d = 1e30;
    for (int k = 0; k < count; ++k)
      for (const auto& [q, piece] : around[k]->points) {
        const double d = (q - p).norm();
        if (d <= r && d < best_d) best_d = d, best = piece;
      }
    return best;
  }
  // f(a, b) for pieces a != b with points within r (<= the cell size) of each other, unless
  // settled(a, b) already holds (the pair need not be found again); pairs of cells that hold one
  // and the same piece are not looked into.
  template <class F, class Settled>
  void close_pairs(double r, F&& f, Settled&& settled) const {
    for (const auto& [k, cell] : cells_) {
      const Eigen::Vector3i c = cell_from_key(k);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
            if (it == cells_.end()) continue;
            const Cell& other = it->second;
            if (cell.only >= 0 && cell.only == other.only) continue;
            for (const auto& [p, a] : cell.points)
              for (const auto& [q, b] : other.points)
                if (a != b && !settled(a, b) && (q - p).norm() <= r) f(a, b);
          }
    }
  }

 private:
  static constexpr int kEmpty = -1, kMixed = -2;
  struct Cell {
    std::vector<std::pair<Eigen::Vector3d, int>> points;
    int only = kEmpty;  // the piece all its points belong to, or kMixed
  };
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    return Eigen::Vector3i(int(std::floor(p.x() / cell_)), int(std::floor(p.y() / cell_)), int(std::floor(p.z() / cell_)));
  }
  static constexpr long long kOffset = 1 << 20, kField = (1LL << 21) - 1;
  static long long key(const Eigen::Vector3i& c) {
    return ((long long)(c.x() + kOffset) << 42) | ((long long)(c.y() + kOffset) << 21) | (long long)(c.z() + kOffset);
  }
  static Eigen::Vector3i cell_from_key(long long k) {
    return Eigen::Vector3i(int((k >> 42) - kOffset), int(((k >> 21) & kField) - kOffset), int((k & kField) - kOffset));
  }
  double cell_;
  std::unordered_map<long long, Cell> cells_;
};

}  // namespace

const char* object_status_name(ObjectStatus s) {
  switch (s) {
    case ObjectStatus::Confirmed: return "confirmed";
    case ObjectStatus::Phantom: return "phantom";
    default: return "ambiguous";
  }
}

std::vector<Eigen::Vector3d> surface_samples(const TriangleMesh& mesh, double spacing_mm) {
  std::vector<Eigen::Vector3d> out = mesh.vertices;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = int(std::ceil(longest / spacing_mm));
    if (n <= 1) continue;
    for (int i = 0; i <= n; ++i)
      for (int k = 0; i + k <= n; ++k) {
        if ((i == 0 && k == 0) || (i == n && k == 0) || (i == 0 && k == n)) continue;  // the vertices
        out.push_back(a + (b - a) * (double(i) / n) + (c - a) * (double(k) / n));
      }
  }
  return out;
}

std::vector<SceneObject> separate_objects(const TriangleMesh& model, const LaserSurface& laser,
                                          const SceneObjectSettings& s, const BeamModel* beams, const BeamData* solid,
                                          const SceneViews* views) {
  const std::vector<TriangleMesh> pieces = connected_components(model);
  const int n = int(pieces.size());
  // Pieces within join_gap_mm of each other are one object: their surface samples, gridded.
  const double cell = std::max(s.join_gap_mm, s.laser_near_mm);
  const double spacing = std::min(cell, 2.0);
  PointGrid grid(cell);
  std::vector<std::vector<Eigen::Vector3d>> samples{size_t(n)};
  for (int i = 0; i < n; ++i) {
    samples[size_t(i)] = surface_samples(pieces[size_t(i)], spacing);
    for (const auto& p : samples[size_t(i)]) grid.add(p, i);
  }
  UnionFind joined(n);
  grid.close_pairs(
      s.join_gap_mm, [&](int a, int b) { joined.join(a, b); }, [&](int a, int b) { return joined.find(a) == joined.find(b); });
  std::unordered_map<int, size_t> object_of_root;
  std::vector<SceneObject> joined_objects;
  for (int i = 0; i < n; ++i) {
    auto [it, fresh] = object_of_root.try_emplace(joined.find(i), joined_objects.size());
    if (fresh) joined_objects.emplace_back();
    append_mesh(joined_objects[it->second].mesh, pieces[size_t(i)]);
  }
  // Objects that are two touching, split.
  std::vector<SceneObject> objects;
  std::vector<std::string> split_notes;
  for (SceneObject& o : joined_objects) {
    std::optional<TouchSplit> split;
    if (beams && solid && mesh_volume(o.mesh) >= 2 * s.min_volume_mm3)
      split = split_touching(o.mesh, *beams, *solid, s.touching);
    if (!split) {
      objects.push_back(std::move(o));
      split_notes.emplace_back();
      continue;
    }
    char b[200];
    if (split->rule == TouchSplit::Rule::HeightStep)
      std::snprintf(b, sizeof b, "; split from the %zu parts of one piece: the top steps %.0f mm along a %.0f mm contact",
                    split->parts.size(), split->step_mm, split->contact_mm);
    else
      std::snprintf(b, sizeof b, "; split from the %zu parts of one piece: its footprint narrows to %.0f mm between parts %.0f mm across",
                    split->parts.size(), split->neck_mm, split->part_width_mm);
    for (TriangleMesh& part : split->parts) {
      SceneObject p;
      p.mesh = std::move(part);
      p.split_from_neighbour = true;
      objects.push_back(std::move(p));
      split_notes.emplace_back(b);
    }
  }
  // The laser points on each object: the nearest object within laser_near_mm.
  PointGrid on_objects(cell);
  for (size_t k = 0; k < objects.size(); ++k)
    for (const auto& p : surface_samples(objects[k].mesh, spacing)) on_objects.add(p, int(k));
  for (const LaserPoint& lp : laser.surface) {
    const int best = on_objects.nearest_within(lp.world, s.laser_near_mm);
    if (best >= 0) ++objects[size_t(best)].laser_points;
  }
  std::vector<SceneObject> kept;
  std::vector<std::string> kept_notes;
  for (size_t k = 0; k < objects.size(); ++k) {
    SceneObject& o = objects[k];
    o.volume_mm3 = mesh_volume(o.mesh);
    if (o.volume_mm3 < s.min_volume_mm3) continue;
    mesh_bounds(o.mesh, o.lo, o.hi);
    if (o.laser_points < s.min_laser_points && o.lo.z() > s.floating_mm) continue;
    kept.push_back(std::move(o));
    kept_notes.push_back(split_notes[k]);
  }
  // The views that need each object, every kept object explaining its own pixels.
  // Only an object the laser did not confirm is tested: the views decide nothing for the others.
  const bool tested = views && views->silhouettes && views->poses;
  if (tested) {
    std::vector<const TriangleMesh*> meshes;
    std::vector<char> unconfirmed;
    for (const SceneObject& o : kept) {
      meshes.push_back(&o.mesh);
      unconfirmed.push_back(o.laser_points < s.min_laser_points);
    }
    if (std::count(unconfirmed.begin(), unconfirmed.end(), 1) > 0) {
      const std::vector<ViewSupport> support =
          view_support(meshes, *views->silhouettes, *views->poses, views->support, unconfirmed);
      for (size_t k = 0; k < kept.size(); ++k) kept[k].views_needing = support[k].views_needing;
    }
  }
  for (size_t k = 0; k < kept.size(); ++k) {
    SceneObject& o = kept[k];
    char b[300];
    if (o.laser_points >= s.min_laser_points) {
      o.status = ObjectStatus::Confirmed;
      std::snprintf(b, sizeof b, "the laser stripe landed on it (%d points)", o.laser_points);
    } else if (tested && o.views_needing == 0) {
      o.status = ObjectStatus::Phantom;
      std::snprintf(b, sizeof b,
                    "the laser stripe landed on it at %d points (under %d) and no view needs it (no pixel it "
                    "projects to is its alone: each is another object's, or background): a phantom where the views' "
                    "cones cross, neither planned on nor around",
                    o.laser_points, s.min_laser_points);
    } else {
      o.status = ObjectStatus::Ambiguous;
      std::snprintf(b, sizeof b,
                    "the laser stripe landed on it at %d points (under %d): it may be a phantom where the views' "
                    "cones cross, or an object the sweep missed",
                    o.laser_points, s.min_laser_points);
    }
    o.evidence = b;
    if (o.status == ObjectStatus::Ambiguous && o.views_needing > 0) {
      std::snprintf(b, sizeof b, "; %d of %zu views need it", o.views_needing, views->silhouettes->size());
      o.evidence += b;
    }
    o.evidence += kept_notes[k];
  }
  // The one object left on the table that some view needs is planned on whatever the laser saw of
  // it, as the single-object cycle plans: left ambiguous, it would stay on the table for good (a
  // plate the sweep caught at 16 points, eval seed 74). With neighbours, a volume no
  // laser point confirms stays ambiguous: it may be hull excess between them.
  int standing = 0;
  for (const SceneObject& o : kept) standing += o.status != ObjectStatus::Phantom;
  if (standing == 1)
    for (SceneObject& o : kept)
      if (o.status == ObjectStatus::Ambiguous && o.views_needing > 0) {
        o.status = ObjectStatus::Confirmed;
        char b[300];
        std::snprintf(b, sizeof b,
                      "the only object on the table, and %d of %zu views need it (the laser stripe landed on it at "
                      "%d points, under %d): planned on as the single-object cycle plans",
                      o.views_needing, views->silhouettes->size(), o.laser_points, s.min_laser_points);
        const size_t split_note = o.evidence.find("; split from");
        o.evidence = b + (split_note == std::string::npos ? std::string() : o.evidence.substr(split_note));
      }
  std::stable_sort(kept.begin(), kept.end(),
                   [](const SceneObject& a, const SceneObject& b) { return a.volume_mm3 > b.volume_mm3; });
  return kept;
}

void prepare_scene_capture(Capture& c, const LaserExtractSettings& laser_settings) {
  c.outside_image = OutsideImage::Keep;
  if (c.overview) {
    View top = *c.overview;
    top.image_file.clear();  // written as the next numbered view
    c.views.push_back(std::move(top));
  }
  fit_scene_top(c, c.workspace.max.z(), laser_settings);
}

void fit_scene_top(Capture& c, double full_top_mm, const LaserExtractSettings& laser_settings) {
  c.workspace.max.z() = full_top_mm;
  if (!c.laser) return;
  const LaserSurface laser = extract_laser_surface(c, laser_settings);
  if (laser.surface.empty()) return;
  constexpr double kMarginMm = 10.0;
  double top = 0;
  for (const LaserPoint& p : laser.surface) top = std::max(top, p.world.z());
  c.workspace.max.z() = std::clamp(top + kMarginMm, c.workspace.min.z() + kMarginMm, full_top_mm);
}

}  // namespace beamgrasp
