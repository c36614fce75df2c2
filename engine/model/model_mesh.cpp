#include "engine/model/model_mesh.hpp"
#include "engine/core/huge_pages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include <tbb/parallel_for.h>

namespace beamgrasp {

namespace {

// Signed distance along a beam from s to the boundary of its intervals, clamped to [-cap, cap].
double signed_distance(const double* iv, int n, double s, double cap) {
  double best = -cap;
  for (int i = 0; i < n; ++i) {
    const double a = iv[2 * i], b = iv[2 * i + 1];
    if (s >= a && s <= b) return std::min(cap, std::min(s - a, b - s));
    best = std::max(best, -std::min(std::abs(s - a), std::abs(s - b)));
  }
  return std::max(best, -cap);
}

// A tetrahedron's corners on one side of the surface: at most four, no allocation.
struct SmallList {
  int item[4];
  int n = 0;
  void push_back(int v) { item[n++] = v; }
  bool empty() const { return n == 0; }
  size_t size() const { return size_t(n); }
  int operator[](size_t i) const { return item[i]; }
  const int* begin() const { return item; }
  const int* end() const { return item + n; }
};

// The probe's point test: the mask read bilinearly, inside at 0.5 or more. Its boundary is the
// mask's half-level line, which cuts the pixels' staircase along a slanted edge; the nearest-pixel
// test (which carving uses) follows the staircase, and vertices placed on it tilt the facets of a
// flat face by several degrees. Off the image's inner border: the carving's test.
bool inside_at(const kernels::SilhouetteView& view, const kernels::BeamInCamera& line, double s) {
  double c[3];
  kernels::beam_point_in_camera(line, s, c);
  if (!(c[2] > view.min_depth)) return false;
  double u, v;
  kernels::camera_to_pixel(view.camera, c, u, v);
  if (!(u > 0 && v > 0 && u < view.camera.width - 1 && v < view.camera.height - 1))
    return kernels::point_inside_view_at(view, line, s);
  const int iu = int(u), iv = int(v);
  const double fu = u - iu, fv = v - iv;
  auto set = [&](int a, int b) { return view.mask[long(b) * view.stride + a] ? 1.0 : 0.0; };
  const double level = (1 - fv) * ((1 - fu) * set(iu, iv) + fu * set(iu + 1, iv)) +
                       fv * ((1 - fu) * set(iu, iv + 1) + fu * set(iu + 1, iv + 1));
  return level >= 0.5;
}

// Where the segment from `in` (inside the model) to `out` (outside) leaves the silhouettes, as a
// fraction of its length, or a negative value when they do not bound it there: no view puts `out`
// outside (the model ends there for another reason, the laser's carving), or a view that does
// puts `in` outside too. Only the views that exclude `out` are bisected: within one cell the
// silhouette boundary is crossed once. The answer is the final bracket's midpoint (unbiased).
double silhouette_exit(const std::vector<kernels::SilhouetteView>& views, const Eigen::Vector3d& in,
                       const Eigen::Vector3d& out) {
  constexpr int kMaxLimiting = 8;
  int limiting[kMaxLimiting], n = 0;
  kernels::BeamInCamera line[kMaxLimiting];
  for (size_t v = 0; v < views.size() && n < kMaxLimiting; ++v) {
    // The segment as a "beam" in this camera, s in [0, 1].
    kernels::BeamInCamera l;
    const kernels::ProjectionCamera& c = views[v].camera;
    double a[3], b[3];
    kernels::world_to_camera(c, in.x(), in.y(), in.z(), a);
    kernels::world_to_camera(c, out.x(), out.y(), out.z(), b);
    for (int q = 0; q < 3; ++q) {
      l.base[q] = a[q];
      l.dir[q] = b[q] - a[q];
    }
    if (inside_at(views[v], l, 1.0)) continue;
    if (!inside_at(views[v], l, 0.0)) return -1;
    limiting[n] = int(v);
    line[n++] = l;
  }
  if (n == 0) return -1;
  double lo = 0, hi = 1;
  for (int step = 0; step < 7; ++step) {
    const double mid = 0.5 * (lo + hi);
    bool inside = true;
    for (int q = 0; q < n && inside; ++q) inside = inside_at(views[limiting[q]], line[q], mid);
    (inside ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// True when every view holds the point (the probe's test).
bool inside_silhouettes(const std::vector<kernels::SilhouetteView>& views, const Eigen::Vector3d& p) {
  for (const kernels::SilhouetteView& v : views) {
    kernels::BeamInCamera l{};
    kernels::world_to_camera(v.camera, p.x(), p.y(), p.z(), l.base);
    if (!inside_at(v, l, 0.0)) return false;
  }
  return true;
}

}  // namespace

TriangleMesh extract_model_mesh(const BeamModel& m, const BeamData& d,
                                const std::vector<kernels::SilhouetteView>& carved_from) {
  // 1. Node values on the padded grid (nx + 2) x (ny + 2) x (nz + 2), held only over the model's
  // box: a node is inside only where both its beams hold material, so every cell with surface has
  // its corners within one node of the box of such nodes. Outside that margin no value is read; on
  // it the values are real (an outside corner's own stack distance places an edge's vertex). At
  // 0.5 mm the whole grid is 14 M nodes and a part fills a few percent of it.
  const int gx = m.nx + 2, gy = m.ny + 2, gz = m.nz + 2;
  // A generous clamp keeps the field linear across a nearly horizontal face (its distance along x
  // or y to the interval end is long), so crossings on the z edges are interpolated, not stepped.
  const double cap = 8.0 * m.beam_size;
  // The box of inside-capable nodes, in padded coordinates: x beams give its j and k, y beams its i and k.
  int lo[3] = {gx, gy, gz}, hi[3] = {-1, -1, -1};
  for (int k = 0; k < m.nz; ++k)
    for (int j = 0; j < m.ny; ++j)
      if (d.count[k * m.ny + j] > 0) {
        lo[1] = std::min(lo[1], j + 1), hi[1] = std::max(hi[1], j + 1);
        lo[2] = std::min(lo[2], k + 1), hi[2] = std::max(hi[2], k + 1);
      }
  int klo_y = gz, khi_y = -1;
  for (int k = 0; k < m.nz; ++k)
    for (int i = 0; i < m.nx; ++i)
      if (d.count[m.nx_beams() + k * m.nx + i] > 0) {
        lo[0] = std::min(lo[0], i + 1), hi[0] = std::max(hi[0], i + 1);
        klo_y = std::min(klo_y, k + 1), khi_y = std::max(khi_y, k + 1);
      }
  lo[2] = std::max(lo[2], klo_y);
  hi[2] = std::min(hi[2], khi_y);
  TriangleMesh mesh;
  for (int a = 0; a < 3; ++a)
    if (lo[a] > hi[a]) return mesh;  // no node is inside
  const int dims[3] = {gx, gy, gz};
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, lo[a] - 1);
    hi[a] = std::min(dims[a] - 1, hi[a] + 1);
  }
  const int bx = hi[0] - lo[0] + 1, by = hi[1] - lo[1] + 1, bz = hi[2] - lo[2] + 1;
  // Each node keeps both beams' distances: the surface is where either one ends (the model is the
  // intersection of the two stacks), so each edge's vertex is found from each constraint on its own.
  std::vector<float, HugePageAllocator<float>> fx(size_t(bx) * by * bz, float(-cap)), fy(fx.size(), float(-cap));
  std::vector<float, HugePageAllocator<float>> f(fx.size(), float(-cap));  // min of the two: inside when > 0
  // Padded grid node (i, j, k) in the box's arrays; its whole-grid index names it (edge keys).
  auto idx = [&](int i, int j, int k) { return (size_t(k - lo[2]) * by + size_t(j - lo[1])) * bx + size_t(i - lo[0]); };
  auto grid_index = [&](int i, int j, int k) { return (size_t(k) * gy + j) * gx + i; };
  // row_lit marks the box's node rows along x holding a positive value. Slices of z on every core:
  // each node is written once, from its own two beams.
  std::vector<char> row_lit(size_t(by) * bz, 0);
  auto lit = [&](int j, int k) { return row_lit[size_t(k - lo[2]) * by + size_t(j - lo[1])] != 0; };
  tbb::parallel_for(std::max(lo[2], 1), std::min(hi[2], m.nz) + 1, [&](int kk) {
    const int k = kk - 1;
    for (int jj = std::max(lo[1], 1); jj <= std::min(hi[1], m.ny); ++jj) {
      const int j = jj - 1;
      const int bxb = k * m.ny + j;
      bool any = false;
      for (int ii = std::max(lo[0], 1); ii <= std::min(hi[0], m.nx); ++ii) {
        const int i = ii - 1;
        const int byb = m.nx_beams() + k * m.nx + i;
        double vx = signed_distance(d.of(bxb), d.count[bxb], m.x_centre(i), cap);
        double vy = signed_distance(d.of(byb), d.count[byb], m.y_centre(j), cap);
        if (vx == 0.0) vx = -1e-6;  // no value exactly on the surface
        if (vy == 0.0) vy = -1e-6;
        const size_t n = idx(ii, jj, kk);
        fx[n] = float(vx);
        fy[n] = float(vy);
        f[n] = std::min(fx[n], fy[n]);
        any = any || f[n] > 0;
      }
      row_lit[size_t(kk - lo[2]) * by + size_t(jj - lo[1])] = any;
    }
  });
  // A corner of the tetrahedra: a grid node, or the centre of a cube split around it.
  struct Corner {
    size_t key;               // grid node index, or node count + the cube's lowest node index
    Eigen::Vector3d pos;
    float f, fx, fy;
    bool inside() const { return f > 0; }
  };
  // Where a grid edge leaves the model: from its inside corner, the first place where either
  // stack's interval ends. Each stack's distance is interpolated on its own; a distance clamped at
  // -cap (an empty beam, or one whose end is further than cap) says only that the surface lies
  // somewhere between the two corners, and the midpoint is the unbiased guess. Interpolating the
  // minimum of the two instead pulls every vertex towards the inside corner wherever the other stack
  // is the nearer one: the inward bias of the model's surface.
  auto exit_fraction = [&](const Corner& in, const Corner& out) {
    double t = 1.0;
    for (const auto [vi, vo] : {std::pair<double, double>{in.fx, out.fx}, {in.fy, out.fy}}) {
      if (vo > 0) continue;  // this stack keeps the outside corner: not where the model ends
      const double tc = vo <= -cap + 1e-6 ? 0.5 : vi / (vi - vo);
      t = std::min(t, tc);
    }
    // A grid node inside has both distances positive, so t is in (0, 1] already; a cube's centre
    // that the silhouettes put inside may not, and its vertex must stay on the edge.
    return std::clamp(t, 0.0, 1.0);
  };
  auto node_pos = [&](int i, int j, int k) {
    return Eigen::Vector3d(m.x_centre(i - 1), m.y_centre(j - 1), m.z_centre(k - 1));
  };
  // 2. Marching tetrahedra, vertices shared through their edge.
  std::unordered_map<std::uint64_t, int> edge_vertex;
  auto vertex_on = [&](const Corner& a, const Corner& b) {
    const std::uint64_t key = a.key < b.key ? (std::uint64_t(a.key) << 32) | std::uint64_t(b.key)
                                            : (std::uint64_t(b.key) << 32) | std::uint64_t(a.key);
    auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const Corner& in = a.inside() ? a : b;
    const Corner& out = a.inside() ? b : a;
    double t = exit_fraction(in, out);
    // An edge along no beam (a z edge, a diagonal, an edge to a cube's centre): no interval end
    // says where it crosses; the silhouettes do.
    const Eigen::Vector3d step = out.pos - in.pos;
    const bool along_a_beam = step.z() == 0 && (step.x() == 0 || step.y() == 0);
    if (!along_a_beam && !carved_from.empty()) {
      const double ts = silhouette_exit(carved_from, in.pos, out.pos);
      if (ts >= 0) t = ts;
    }
    mesh.vertices.push_back(in.pos + t * step);
    const int id = int(mesh.vertices.size()) - 1;
    edge_vertex.emplace(key, id);
    return id;
  };
  auto march = [&](const Corner* c[4]) {
    SmallList in, out;
    for (int q = 0; q < 4; ++q) (c[q]->inside() ? in : out).push_back(q);
    if (in.empty() || out.empty()) return;
    Eigen::Vector3d cin = Eigen::Vector3d::Zero(), cout = Eigen::Vector3d::Zero();
    for (int q : in) cin += c[q]->pos;
    for (int q : out) cout += c[q]->pos;
    const Eigen::Vector3d outward = cout / double(out.size()) - cin / double(in.size());
    // Orientation is decided on the edges' midpoints: the same triangle topologically, never
    // degenerate, so a sliver near a corner cannot flip it.
    auto emit = [&](std::pair<int, int> ea, std::pair<int, int> eb, std::pair<int, int> ec) {
      const Eigen::Vector3d ma = 0.5 * (c[ea.first]->pos + c[ea.second]->pos);
      const Eigen::Vector3d mb = 0.5 * (c[eb.first]->pos + c[eb.second]->pos);
      const Eigen::Vector3d mc = 0.5 * (c[ec.first]->pos + c[ec.second]->pos);
      int a = vertex_on(*c[ea.first], *c[ea.second]), b = vertex_on(*c[eb.first], *c[eb.second]),
          d = vertex_on(*c[ec.first], *c[ec.second]);
      if ((mb - ma).cross(mc - ma).dot(outward) < 0) std::swap(b, d);
      mesh.triangles.emplace_back(a, b, d);
    };
    if (in.size() == 1 || out.size() == 1) {
      const int lone = in.size() == 1 ? in[0] : out[0];
      const auto& others = in.size() == 1 ? out : in;
      emit({lone, others[0]}, {lone, others[1]}, {lone, others[2]});
    } else {
      // Quad between edges in0-out0, in0-out1, in1-out1, in1-out0.
      emit({in[0], out[0]}, {in[0], out[1]}, {in[1], out[1]});
      emit({in[0], out[0]}, {in[1], out[1]}, {in[1], out[0]});
    }
  };
  static const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  // The six tetrahedra around the main diagonal 0-6 (Kuhn's split). Every face is cut along its
  // diagonal from the low-low to the high-high corner, the same in every cube, so faces conform.
  static const int tets[6][4] = {{0, 5, 1, 6}, {0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}};
  // Each face's corners in order round it, from its low-low corner: its Kuhn diagonal is q0-q2.
  static const int faces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 2, 6, 7}, {0, 3, 7, 4}, {1, 2, 6, 5}};
  // A face with one corner inside (or one outside) whose lone corner is off the Kuhn diagonal is
  // cut along the other diagonal, through that corner: the vertex on it then lands on the model's
  // convex (concave) edge itself, where the Kuhn diagonal would bevel the edge off. Only the
  // face's own values decide, so both cubes sharing it cut it alike; a cube with such a face is
  // split into twelve tetrahedra around its centre, two on each face.
  auto anti_diagonal = [&](const size_t id[8], int face) {
    const int* q = faces[face];
    int in = 0;
    for (int r = 0; r < 4; ++r) in += f[id[q[r]]] > 0;
    if (in != 1 && in != 3) return false;
    const bool lone_inside = in == 1;
    return (f[id[q[1]]] > 0) == lone_inside || (f[id[q[3]]] > 0) == lone_inside;
  };
  const size_t node_count = size_t(gx) * gy * gz;
  for (int k = lo[2]; k < hi[2]; ++k)
    for (int j = lo[1]; j < hi[1]; ++j) {
      // A row of cells whose four node rows hold no positive value has no surface.
      if (!lit(j, k) && !lit(j + 1, k) && !lit(j, k + 1) && !lit(j + 1, k + 1)) continue;
      for (int i = lo[0]; i < hi[0]; ++i) {
        size_t id[8], key[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          id[c] = idx(i + corner[c][0], j + corner[c][1], k + corner[c][2]);
          key[c] = grid_index(i + corner[c][0], j + corner[c][1], k + corner[c][2]);
          inside += f[id[c]] > 0;
        }
        if (inside == 0 || inside == 8) continue;
        Corner cs[9];
        for (int c = 0; c < 8; ++c)
          cs[c] = {key[c], node_pos(i + corner[c][0], j + corner[c][1], k + corner[c][2]), f[id[c]], fx[id[c]], fy[id[c]]};
        bool flip[6], any_flip = false;
        for (int face = 0; face < 6; ++face) any_flip |= flip[face] = !carved_from.empty() && anti_diagonal(id, face);
        if (!any_flip) {
          for (const auto& t : tets) {
            const Corner* c[4] = {&cs[t[0]], &cs[t[1]], &cs[t[2]], &cs[t[3]]};
            march(c);
          }
          continue;
        }
        // The centre: the corners' mean, for each stack (so its sign, and an edge's vertex where
        // no silhouette bounds it, follow the same rule as the nodes').
        Corner& centre = cs[8];
        centre.key = node_count + key[0];
        centre.pos = Eigen::Vector3d::Zero();
        double sx = 0, sy = 0;
        for (int c = 0; c < 8; ++c) {
          centre.pos += cs[c].pos / 8.0;
          sx += cs[c].fx / 8.0;
          sy += cs[c].fy / 8.0;
        }
        centre.fx = float(sx);
        centre.fy = float(sy);
        centre.f = std::min(centre.fx, centre.fy);
        if (centre.f == 0.0f) centre.f = centre.fx = centre.fy = -1e-6f;
        // Where the silhouettes alone bound the cube (each outside corner is outside one of them),
        // they decide the centre too: the corners' mean misjudges a centre near a convex edge.
        if (!carved_from.empty()) {
          bool bounded = true;
          for (int c = 0; c < 8 && bounded; ++c) bounded = cs[c].inside() || !inside_silhouettes(carved_from, cs[c].pos);
          if (bounded) {
            const bool in = inside_silhouettes(carved_from, centre.pos);
            if (in != centre.inside()) centre.f = in ? 1e-6f : -1e-6f;
          }
        }
        for (int face = 0; face < 6; ++face) {
          const int* q = faces[face];
          const int a = flip[face] ? q[1] : q[0], b = flip[face] ? q[2] : q[1], d = flip[face] ? q[3] : q[2],
                    e = flip[face] ? q[0] : q[3];
          // The face's two triangles (a, b, d) and (a, d, e), each with the centre.
          const Corner* t1[4] = {&cs[a], &cs[b], &cs[d], &centre};
          const Corner* t2[4] = {&cs[a], &cs[d], &cs[e], &centre};
          march(t1);
          march(t2);
        }
      }
    }
  return mesh;
}

std::vector<Eigen::Vector3d> beam_surface_points(const BeamModel& m, const BeamData& d) {
  std::vector<Eigen::Vector3d> pts;
  for (int b = 0; b < m.beam_count(); ++b) {
    const kernels::BeamLine l = m.line(b);
    for (int i = 0; i < d.count[b]; ++i)
      for (int e = 0; e < 2; ++e) {
        Eigen::Vector3d p(l.origin[0], l.origin[1], l.origin[2]);
        p[l.axis] = d.of(b)[2 * i + e];
        // Nudge inwards by a hair so the point tests inside its own beam's interval.
        const Eigen::Vector3d q = p;
        Eigen::Vector3d probe = q;
        probe[l.axis] += e == 0 ? 1e-6 : -1e-6;
        if (model_contains(m, d, probe)) pts.push_back(q);
      }
  }
  return pts;
}

}  // namespace beamgrasp
