#include "engine/model_mesh.hpp"
#include "engine/huge_pages.hpp"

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

}  // namespace

TriangleMesh extract_model_mesh(const BeamModel& m, const BeamData& d) {
  // 1. Node values on the padded grid (nx + 2) x (ny + 2) x (nz + 2).
  const int gx = m.nx + 2, gy = m.ny + 2, gz = m.nz + 2;
  // A generous clamp keeps the field linear across a nearly horizontal face (its distance along x
  // or y to the interval end is long), so crossings on the z edges are interpolated, not stepped.
  const double cap = 8.0 * m.beam_size;
  // Each node keeps both beams' distances: the surface is where either one ends (the model is the
  // intersection of the two stacks), so each edge's vertex is found from each constraint on its own.
  std::vector<float, HugePageAllocator<float>> fx(size_t(gx) * gy * gz, float(-cap)), fy(fx.size(), float(-cap));
  std::vector<float, HugePageAllocator<float>> f(fx.size(), float(-cap));  // min of the two: inside when > 0
  auto idx = [&](int i, int j, int k) { return (size_t(k) * gy + j) * gx + i; };
  // A node row along x whose x beam is empty keeps -cap; row_lit marks the node rows holding a
  // positive value. Slices of z on every core: each node is written once, from its own two beams.
  std::vector<char> row_lit(size_t(gy) * gz, 0);
  tbb::parallel_for(0, m.nz, [&](int k) {
    for (int j = 0; j < m.ny; ++j) {
      const int bx = k * m.ny + j;
      bool lit = false;
      for (int i = 0; i < m.nx; ++i) {
        const int by = m.nx_beams() + k * m.nx + i;
        double vx = signed_distance(d.of(bx), d.count[bx], m.x_centre(i), cap);
        double vy = signed_distance(d.of(by), d.count[by], m.y_centre(j), cap);
        if (vx == 0.0) vx = -1e-6;  // no value exactly on the surface
        if (vy == 0.0) vy = -1e-6;
        const size_t n = idx(i + 1, j + 1, k + 1);
        fx[n] = float(vx);
        fy[n] = float(vy);
        f[n] = std::min(fx[n], fy[n]);
        lit = lit || f[n] > 0;
      }
      row_lit[size_t(k + 1) * gy + size_t(j + 1)] = lit;
    }
  });
  // Where a grid edge leaves the model: from its inside node, the first place where either stack's
  // interval ends. Each stack's distance is interpolated on its own; a distance clamped at -cap (an
  // empty beam, or one whose end is further than cap) says only that the surface lies somewhere
  // between the two nodes, and the midpoint is the unbiased guess. Interpolating the minimum of the
  // two instead pulls every vertex towards the inside node wherever the other stack is the nearer
  // one: the inward bias of the model's surface.
  auto exit_fraction = [&](size_t in, size_t out) {
    double t = 1.0;
    for (const auto* c : {&fx, &fy}) {
      const double vi = (*c)[in], vo = (*c)[out];
      if (vo > 0) continue;  // this stack keeps the outside node: not where the model ends
      const double tc = vo <= -cap + 1e-6 ? 0.5 : vi / (vi - vo);
      t = std::min(t, tc);
    }
    return t;
  };
  auto node_pos = [&](int i, int j, int k) {
    return Eigen::Vector3d(m.x_centre(i - 1), m.y_centre(j - 1), m.z_centre(k - 1));
  };
  // 2. Marching tetrahedra, vertices shared through their grid edge.
  TriangleMesh mesh;
  std::unordered_map<std::uint64_t, int> edge_vertex;
  auto vertex_on = [&](size_t a, const Eigen::Vector3d& pa, size_t b, const Eigen::Vector3d& pb) {
    if (a > b) return -1;  // callers pass ordered pairs
    const std::uint64_t key = (std::uint64_t(a) << 32) | std::uint64_t(b);
    auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const bool a_in = f[a] > 0;
    const double t = a_in ? exit_fraction(a, b) : exit_fraction(b, a);
    mesh.vertices.push_back(a_in ? Eigen::Vector3d(pa + t * (pb - pa)) : Eigen::Vector3d(pb + t * (pa - pb)));
    const int id = int(mesh.vertices.size()) - 1;
    edge_vertex.emplace(key, id);
    return id;
  };
  static const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  static const int tets[6][4] = {{0, 5, 1, 6}, {0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}};
  for (int k = 0; k + 1 < gz; ++k)
    for (int j = 0; j + 1 < gy; ++j) {
      // A row of cells whose four node rows hold no positive value has no surface.
      if (!row_lit[size_t(k) * gy + j] && !row_lit[size_t(k) * gy + j + 1] && !row_lit[size_t(k + 1) * gy + j] &&
          !row_lit[size_t(k + 1) * gy + j + 1])
        continue;
      for (int i = 0; i + 1 < gx; ++i) {
        size_t id[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          id[c] = idx(i + corner[c][0], j + corner[c][1], k + corner[c][2]);
          inside += f[id[c]] > 0;
        }
        if (inside == 0 || inside == 8) continue;
        Eigen::Vector3d pos[8];
        for (int c = 0; c < 8; ++c) pos[c] = node_pos(i + corner[c][0], j + corner[c][1], k + corner[c][2]);
        for (const auto& t : tets) {
          SmallList in, out;
          for (int q = 0; q < 4; ++q) (f[id[t[q]]] > 0 ? in : out).push_back(t[q]);
          if (in.empty() || out.empty()) continue;
          auto v = [&](int a, int b) {
            return id[a] < id[b] ? vertex_on(id[a], pos[a], id[b], pos[b]) : vertex_on(id[b], pos[b], id[a], pos[a]);
          };
          Eigen::Vector3d cin = Eigen::Vector3d::Zero(), cout = Eigen::Vector3d::Zero();
          for (int q : in) cin += pos[q];
          for (int q : out) cout += pos[q];
          const Eigen::Vector3d outward = cout / double(out.size()) - cin / double(in.size());
          // Orientation is decided on the edges' midpoints: the same triangle topologically, never
          // degenerate, so a sliver near a node cannot flip it.
          auto emit = [&](std::pair<int, int> ea, std::pair<int, int> eb, std::pair<int, int> ec) {
            const Eigen::Vector3d ma = 0.5 * (pos[ea.first] + pos[ea.second]);
            const Eigen::Vector3d mb = 0.5 * (pos[eb.first] + pos[eb.second]);
            const Eigen::Vector3d mc = 0.5 * (pos[ec.first] + pos[ec.second]);
            int a = v(ea.first, ea.second), b = v(eb.first, eb.second), c = v(ec.first, ec.second);
            if ((mb - ma).cross(mc - ma).dot(outward) < 0) std::swap(b, c);
            mesh.triangles.emplace_back(a, b, c);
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
