#include "engine/model/model_mesh.hpp"
#include "engine/core/huge_pages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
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

// The silhouettes the beams were carved from, and the level their masks are read at.
struct SilhouetteProbe {
  const std::vector<kernels::SilhouetteView>& views;
  double level = 0.5;
  bool empty() const { return views.empty(); }
};

// The probe's point test: the mask read bilinearly, inside at `level` (0.5) or more. Its boundary
// is the mask's half-level line, which cuts the pixels' staircase along a slanted edge; the
// nearest-pixel test (which carving uses) follows the staircase, and vertices placed on it tilt the
// facets of a flat face by several degrees. A lower level moves the line outwards by about as much
// of a pixel, as the carve's boundary moves with ModelSettings::rim_tolerance_px. Off the image's
// inner border: the carving's test.
bool inside_at(const kernels::SilhouetteView& view, const kernels::BeamInCamera& line, double s, double threshold) {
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
  return level >= threshold;
}

// Where the segment from `in` (inside the model) to `out` (outside) leaves the silhouettes, as a
// fraction of its length, or a negative value when they do not bound it there: no view puts `out`
// outside (the model ends there for another reason, the laser's carving), or a view that does
// puts `in` outside too. Only the views that exclude `out` are bisected: within one cell the
// silhouette boundary is crossed once. The answer is the final bracket's midpoint (unbiased).
double silhouette_exit(const SilhouetteProbe& probe, const Eigen::Vector3d& in, const Eigen::Vector3d& out) {
  const std::vector<kernels::SilhouetteView>& views = probe.views;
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
    if (inside_at(views[v], l, 1.0, probe.level)) continue;
    if (!inside_at(views[v], l, 0.0, probe.level)) return -1;
    limiting[n] = int(v);
    line[n++] = l;
  }
  if (n == 0) return -1;
  double lo = 0, hi = 1;
  for (int step = 0; step < 7; ++step) {
    const double mid = 0.5 * (lo + hi);
    bool inside = true;
    for (int q = 0; q < n && inside; ++q) inside = inside_at(views[limiting[q]], line[q], mid, probe.level);
    (inside ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// True when every view holds the point (the probe's test).
bool inside_silhouettes(const SilhouetteProbe& probe, const Eigen::Vector3d& p) {
  for (const kernels::SilhouetteView& v : probe.views) {
    kernels::BeamInCamera l{};
    kernels::world_to_camera(v.camera, p.x(), p.y(), p.z(), l.base);
    if (!inside_at(v, l, 0.0, probe.level)) return false;
  }
  return true;
}

// The nodes that can be inside, as a box in padded grid coordinates (the grid is (nx + 2) x
// (ny + 2) x (nz + 2)): a node is inside only where both its beams hold material, so every cell
// with surface has its corners within one node of the box of such nodes, which is grown by one.
// Empty when no node can be inside.
struct NodeBox {
  int lo[3], hi[3];
};
std::optional<NodeBox> inside_capable_box(const BeamModel& m, const BeamData& d) {
  const int dims[3] = {m.nx + 2, m.ny + 2, m.nz + 2};
  NodeBox b{{dims[0], dims[1], dims[2]}, {-1, -1, -1}};
  // x beams give the box's j and k, y beams its i and k.
  for (int k = 0; k < m.nz; ++k)
    for (int j = 0; j < m.ny; ++j)
      if (d.count[k * m.ny + j] > 0) {
        b.lo[1] = std::min(b.lo[1], j + 1), b.hi[1] = std::max(b.hi[1], j + 1);
        b.lo[2] = std::min(b.lo[2], k + 1), b.hi[2] = std::max(b.hi[2], k + 1);
      }
  int klo_y = dims[2], khi_y = -1;
  for (int k = 0; k < m.nz; ++k)
    for (int i = 0; i < m.nx; ++i)
      if (d.count[m.nx_beams() + k * m.nx + i] > 0) {
        b.lo[0] = std::min(b.lo[0], i + 1), b.hi[0] = std::max(b.hi[0], i + 1);
        klo_y = std::min(klo_y, k + 1), khi_y = std::max(khi_y, k + 1);
      }
  b.lo[2] = std::max(b.lo[2], klo_y);
  b.hi[2] = std::min(b.hi[2], khi_y);
  for (int a = 0; a < 3; ++a)
    if (b.lo[a] > b.hi[a]) return std::nullopt;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::max(0, b.lo[a] - 1);
    b.hi[a] = std::min(dims[a] - 1, b.hi[a] + 1);
  }
  return b;
}

// The signed distances to the model's surface at the nodes of the box. Outside the box no value
// is read; on its margin the values are real (an outside corner's own stack distance places an
// edge's vertex). At 0.5 mm the whole grid is 14 M nodes and a part fills a few percent of it.
struct NodeField {
  const BeamModel& m;
  NodeBox box;
  int gx, gy, gz;  // the padded grid
  int bx, by, bz;  // the box
  // A generous clamp keeps the field linear across a nearly horizontal face (its distance along x
  // or y to the interval end is long), so crossings on the z edges are interpolated, not stepped.
  double cap;
  // Each node keeps both beams' distances: the surface is where either one ends (the model is the
  // intersection of the two stacks), so each edge's vertex is found from each constraint on its own.
  std::vector<float, HugePageAllocator<float>> fx, fy, f;  // f: the min of the two, inside when > 0
  // Which of the box's node rows along x hold a positive value.
  std::vector<char> row_lit;

  NodeField(const BeamModel& model, const BeamData& d, const NodeBox& b)
      : m(model), box(b), gx(model.nx + 2), gy(model.ny + 2), gz(model.nz + 2), bx(b.hi[0] - b.lo[0] + 1),
        by(b.hi[1] - b.lo[1] + 1), bz(b.hi[2] - b.lo[2] + 1), cap(8.0 * model.beam_size),
        fx(size_t(bx) * by * bz, float(-cap)), fy(fx.size(), float(-cap)), f(fx.size(), float(-cap)),
        row_lit(size_t(by) * bz, 0) {
    // Slices of z on every core: each node is written once, from its own two beams.
    tbb::parallel_for(std::max(box.lo[2], 1), std::min(box.hi[2], m.nz) + 1, [&](int kk) {
      const int k = kk - 1;
      for (int jj = std::max(box.lo[1], 1); jj <= std::min(box.hi[1], m.ny); ++jj) {
        const int j = jj - 1;
        const int bxb = k * m.ny + j;
        bool any = false;
        for (int ii = std::max(box.lo[0], 1); ii <= std::min(box.hi[0], m.nx); ++ii) {
          const int i = ii - 1;
          const int byb = m.nx_beams() + k * m.nx + i;
          double vx = signed_distance(d.of(bxb), d.count[bxb], m.x_centre(i), cap);
          double vy = signed_distance(d.of(byb), d.count[byb], m.y_centre(j), cap);
          if (vx == 0.0) vx = -1e-6;  // no value exactly on the surface
          if (vy == 0.0) vy = -1e-6;
          const size_t n = index(ii, jj, kk);
          fx[n] = float(vx);
          fy[n] = float(vy);
          f[n] = std::min(fx[n], fy[n]);
          any = any || f[n] > 0;
        }
        row_lit[size_t(kk - box.lo[2]) * by + size_t(jj - box.lo[1])] = any;
      }
    });
  }
  // Padded grid node (i, j, k) in the box's arrays; its whole-grid index names it (edge keys).
  size_t index(int i, int j, int k) const {
    return (size_t(k - box.lo[2]) * by + size_t(j - box.lo[1])) * bx + size_t(i - box.lo[0]);
  }
  size_t grid_index(int i, int j, int k) const { return (size_t(k) * gy + j) * gx + i; }
  size_t node_count() const { return size_t(gx) * gy * gz; }
  bool lit(int j, int k) const { return row_lit[size_t(k - box.lo[2]) * by + size_t(j - box.lo[1])] != 0; }
  Eigen::Vector3d position(int i, int j, int k) const {
    return Eigen::Vector3d(m.x_centre(i - 1), m.y_centre(j - 1), m.z_centre(k - 1));
  }
};

// A corner of the tetrahedra: a grid node, or the centre of a cube split around it.
struct Corner {
  size_t key;               // grid node index, or node count + the cube's lowest node index
  Eigen::Vector3d pos;
  float f, fx, fy;
  bool inside() const { return f > 0; }
};

// Marching tetrahedra into `mesh`, the vertices shared through their edge.
class TetraMarcher {
 public:
  TetraMarcher(const NodeField& field, const SilhouetteProbe& carved_from, TriangleMesh& mesh)
      : cap_(field.cap), carved_from_(carved_from), mesh_(mesh) {}

  void march(const Corner* c[4]) {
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
      mesh_.triangles.emplace_back(a, b, d);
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
  }

 private:
  // Where a grid edge leaves the model: from its inside corner, the first place where either
  // stack's interval ends. Each stack's distance is interpolated on its own; a distance clamped at
  // -cap (an empty beam, or one whose end is further than cap) says only that the surface lies
  // somewhere between the two corners, and the midpoint is the unbiased guess. Interpolating the
  // minimum of the two instead pulls every vertex towards the inside corner wherever the other stack
  // is the nearer one: the inward bias of the model's surface.
  double exit_fraction(const Corner& in, const Corner& out) const {
    double t = 1.0;
    for (const auto [vi, vo] : {std::pair<double, double>{in.fx, out.fx}, {in.fy, out.fy}}) {
      if (vo > 0) continue;  // this stack keeps the outside corner: not where the model ends
      const double tc = vo <= -cap_ + 1e-6 ? 0.5 : vi / (vi - vo);
      t = std::min(t, tc);
    }
    // A grid node inside has both distances positive, so t is in (0, 1] already; a cube's centre
    // that the silhouettes put inside may not, and its vertex must stay on the edge.
    return std::clamp(t, 0.0, 1.0);
  }

  int vertex_on(const Corner& a, const Corner& b) {
    const std::uint64_t key = a.key < b.key ? (std::uint64_t(a.key) << 32) | std::uint64_t(b.key)
                                            : (std::uint64_t(b.key) << 32) | std::uint64_t(a.key);
    auto it = edge_vertex_.find(key);
    if (it != edge_vertex_.end()) return it->second;
    const Corner& in = a.inside() ? a : b;
    const Corner& out = a.inside() ? b : a;
    double t = exit_fraction(in, out);
    // An edge along no beam (a z edge, a diagonal, an edge to a cube's centre): no interval end
    // says where it crosses; the silhouettes do.
    const Eigen::Vector3d step = out.pos - in.pos;
    const bool along_a_beam = step.z() == 0 && (step.x() == 0 || step.y() == 0);
    if (!along_a_beam && !carved_from_.empty()) {
      const double ts = silhouette_exit(carved_from_, in.pos, out.pos);
      if (ts >= 0) t = ts;
    }
    mesh_.vertices.push_back(in.pos + t * step);
    const int id = int(mesh_.vertices.size()) - 1;
    edge_vertex_.emplace(key, id);
    return id;
  }

  double cap_;
  const SilhouetteProbe& carved_from_;
  TriangleMesh& mesh_;
  std::unordered_map<std::uint64_t, int> edge_vertex_;
};

constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
// The six tetrahedra around the main diagonal 0-6 (Kuhn's split). Every face is cut along its
// diagonal from the low-low to the high-high corner, the same in every cube, so faces conform.
constexpr int kTets[6][4] = {{0, 5, 1, 6}, {0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}};
// Each face's corners in order round it, from its low-low corner: its Kuhn diagonal is q0-q2.
constexpr int kFaces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 2, 6, 7}, {0, 3, 7, 4}, {1, 2, 6, 5}};

// A face with one corner inside (or one outside) whose lone corner is off the Kuhn diagonal is
// cut along the other diagonal, through that corner: the vertex on it then lands on the model's
// convex (concave) edge itself, where the Kuhn diagonal would bevel the edge off. Only the face's
// own values decide, so both cubes sharing it cut it alike; a cube with such a face is split into
// twelve tetrahedra around its centre, two on each face.
bool cut_on_anti_diagonal(const NodeField& field, const size_t id[8], int face) {
  const int* q = kFaces[face];
  int in = 0;
  for (int r = 0; r < 4; ++r) in += field.f[id[q[r]]] > 0;
  if (in != 1 && in != 3) return false;
  const bool lone_inside = in == 1;
  return (field.f[id[q[1]]] > 0) == lone_inside || (field.f[id[q[3]]] > 0) == lone_inside;
}

// The centre of a cube split around it: the corners' mean, for each stack (so its sign, and an
// edge's vertex where no silhouette bounds it, follow the same rule as the nodes'). Where the
// silhouettes alone bound the cube (each outside corner is outside one of them), they decide the
// centre too: the corners' mean misjudges a centre near a convex edge.
Corner cube_centre(const Corner cs[8], size_t key, const SilhouetteProbe& carved_from) {
  Corner centre;
  centre.key = key;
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
  if (!carved_from.empty()) {
    bool bounded = true;
    for (int c = 0; c < 8 && bounded; ++c) bounded = cs[c].inside() || !inside_silhouettes(carved_from, cs[c].pos);
    if (bounded) {
      const bool in = inside_silhouettes(carved_from, centre.pos);
      if (in != centre.inside()) centre.f = in ? 1e-6f : -1e-6f;
    }
  }
  return centre;
}

// The cell whose lowest node is (i, j, k): six tetrahedra, or twelve around its centre when a
// face is cut on its other diagonal.
void march_cell(const NodeField& field, int i, int j, int k, const SilhouetteProbe& carved_from,
                TetraMarcher& marcher) {
  size_t id[8], key[8];
  int inside = 0;
  for (int c = 0; c < 8; ++c) {
    id[c] = field.index(i + kCorner[c][0], j + kCorner[c][1], k + kCorner[c][2]);
    key[c] = field.grid_index(i + kCorner[c][0], j + kCorner[c][1], k + kCorner[c][2]);
    inside += field.f[id[c]] > 0;
  }
  if (inside == 0 || inside == 8) return;
  Corner cs[9];
  for (int c = 0; c < 8; ++c)
    cs[c] = {key[c], field.position(i + kCorner[c][0], j + kCorner[c][1], k + kCorner[c][2]), field.f[id[c]],
             field.fx[id[c]], field.fy[id[c]]};
  bool flip[6], any_flip = false;
  for (int face = 0; face < 6; ++face) any_flip |= flip[face] = !carved_from.empty() && cut_on_anti_diagonal(field, id, face);
  if (!any_flip) {
    for (const auto& t : kTets) {
      const Corner* c[4] = {&cs[t[0]], &cs[t[1]], &cs[t[2]], &cs[t[3]]};
      marcher.march(c);
    }
    return;
  }
  cs[8] = cube_centre(cs, field.node_count() + key[0], carved_from);
  const Corner& centre = cs[8];
  for (int face = 0; face < 6; ++face) {
    const int* q = kFaces[face];
    const int a = flip[face] ? q[1] : q[0], b = flip[face] ? q[2] : q[1], d = flip[face] ? q[3] : q[2],
              e = flip[face] ? q[0] : q[3];
    // The face's two triangles (a, b, d) and (a, d, e), each with the centre.
    const Corner* t1[4] = {&cs[a], &cs[b], &cs[d], &centre};
    const Corner* t2[4] = {&cs[a], &cs[d], &cs[e], &centre};
    marcher.march(t1);
    marcher.march(t2);
  }
}

}  // namespace

TriangleMesh extract_model_mesh(const BeamModel& m, const BeamData& d,
                                const std::vector<kernels::SilhouetteView>& carved_from_views, double outward_px) {
  TriangleMesh mesh;
  // On a straight side between a set and an unset pixel centre the bilinear level falls from 1 to
  // 0 over one pixel: the line at 0.5 - outward_px stands outward_px further out.
  const SilhouetteProbe carved_from{carved_from_views, std::clamp(0.5 - outward_px, 0.01, 0.5)};
  const std::optional<NodeBox> box = inside_capable_box(m, d);
  if (!box) return mesh;  // no node is inside
  const NodeField field(m, d, *box);
  TetraMarcher marcher(field, carved_from, mesh);
  for (int k = box->lo[2]; k < box->hi[2]; ++k)
    for (int j = box->lo[1]; j < box->hi[1]; ++j) {
      // A row of cells whose four node rows hold no positive value has no surface.
      if (!field.lit(j, k) && !field.lit(j + 1, k) && !field.lit(j, k + 1) && !field.lit(j + 1, k + 1)) continue;
      for (int i = box->lo[0]; i < box->hi[0]; ++i) march_cell(field, i, j, k, carved_from, marcher);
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
