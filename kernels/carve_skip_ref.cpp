#include "kernels/carve_skip.hpp"

#include <cmath>

namespace beamgrasp::kernels {

namespace {

constexpr int kDenseRun = 16;  // points tested densely after a probe without margin

// Everything the reference computes for one point, plus what the skip needs.
struct Probe {
  bool inside;
  bool in_front;     // depth above min_depth
  bool has_margin;   // b > 0 and the point lies in the disc
  double margin_n;   // b / L: how far n may move keeping the answer
  double xn, yn;     // normalised coordinates
  double depth;
};

// The reference's point test (point_inside_view_at), written out so that the projection it
// computes also serves the skip; the same operations in the same order, so the same answer.
Probe probe(const SilhouetteView& view, const SkipField& f, const BeamInCamera& line, double s) {
  Probe r{};
  double c[3];
  beam_point_in_camera(line, s, c);
  r.depth = c[2];
  r.in_front = c[2] > view.min_depth;
  if (!r.in_front) {
    r.inside = false;
    return r;
  }
  double u, v;
  camera_to_pixel(view.camera, c, u, v);
  if (!(u > -1e6 && u < 1e6 && v > -1e6 && v < 1e6)) {
    r.inside = view.outside_keep != 0;
    return r;
  }
  const long iu = nearest_int(u), iv = nearest_int(v);  // |u|, |v| < 1e6 here
  if (iu < 0 || iv < 0 || iu >= view.camera.width || iv >= view.camera.height) r.inside = view.outside_keep != 0;
  else r.inside = view.mask[iv * static_cast<long>(view.stride) + iu] != 0;
  const double inv_z = 1.0 / c[2];
  r.xn = c[0] * inv_z;
  r.yn = c[1] * inv_z;
  if (!(r.xn * r.xn + r.yn * r.yn <= f.disc_r2)) return r;
  const long pu = iu + f.pad, pv = iv + f.pad;
  if (pu < 0 || pv < 0 || pu >= view.camera.width + 2 * f.pad || pv >= view.camera.height + 2 * f.pad) return r;
  const double d = f.dist[(pv >> f.block_shift) * static_cast<long>(f.stride) + (pu >> f.block_shift)];
  if (d <= 0) return r;
  const double du = std::fabs(u - static_cast<double>(iu)), dv = std::fabs(v - static_cast<double>(iv));
  const double b = d - (du > dv ? du : dv) - 0.5 - 1e-6;  // 1e-6 px absorbs rounding in u, v
  if (b <= 0) return r;
  r.has_margin = true;
  r.margin_n = b / f.lipschitz_px;
  return r;
}

}  // namespace

double skip_lipschitz_px(const ProjectionCamera& cam, double disc_r2) {
  const double r = std::sqrt(disc_r2), r2 = disc_r2, r4 = r2 * r2, r6 = r4 * r2;
  const double jac = 1.0 + 3.0 * std::fabs(cam.k1) * r2 + 5.0 * std::fabs(cam.k2) * r4 + 7.0 * std::fabs(cam.k3) * r6 +
                     12.0 * (std::fabs(cam.p1) + std::fabs(cam.p2)) * r;
  return (cam.fx > cam.fy ? cam.fx : cam.fy) * jac;
}

void lattice_test_skipping(const SilhouetteView& view, const SkipField& f, const BeamLine& beam, long first,
                           int count, unsigned char* inside, int* probes, LatticeTest dense) {
  int k = 0;
  int n_probes = 0;
  const BeamInCamera line = beam_in_camera(view.camera, beam);
  while (k < count) {
    const double s = beam.lattice_origin + static_cast<double>(first + k) * beam.lattice_step;
    const Probe pr = probe(view, f, line, s);
    ++n_probes;
    inside[k] = pr.inside;
    if (!pr.has_margin || k + 1 == count) {
      ++k;
      // No margin (near the silhouette's edge): the next few points densely, with the SIMD test.
      if (dense && !pr.has_margin && k < count) {
        const int n = count - k < kDenseRun ? count - k : kDenseRun;
        dense(view, beam, first + k, n, inside + k);
        n_probes += n;
        k += n;
      }
      continue;
    }
    // The farthest later point still within the margin: estimate from the next point's motion,
    // then check the candidate itself (shrinking it until it passes).
    double c[3];
    auto normalised_at = [&](int j, double& xn, double& yn, double& depth) {
      beam_point_in_camera(line, beam.lattice_origin + static_cast<double>(first + j) * beam.lattice_step, c);
      depth = c[2];
      const double inv_z = 1.0 / c[2];
      xn = c[0] * inv_z;
      yn = c[1] * inv_z;
    };
    auto fits = [&](int j) {
      double xn, yn, depth;
      normalised_at(j, xn, yn, depth);
      if (!(depth > view.min_depth)) return false;
      if (!(xn * xn + yn * yn <= f.disc_r2)) return false;
      const double dx = xn - pr.xn, dy = yn - pr.yn;
      return dx * dx + dy * dy < pr.margin_n * pr.margin_n;
    };
    double xn1, yn1, d1;
    normalised_at(k + 1, xn1, yn1, d1);
    const double step_n = std::sqrt((xn1 - pr.xn) * (xn1 - pr.xn) + (yn1 - pr.yn) * (yn1 - pr.yn));
    int span = step_n > 0 ? static_cast<int>(pr.margin_n / step_n) : count;
    if (span > count - 1 - k) span = count - 1 - k;
    while (span > 0 && !fits(k + span)) span /= 2;
    for (int j = 1; j <= span; ++j) inside[k + j] = pr.inside;
    k += span + 1;
  }
  if (probes) *probes += n_probes;
}

int carve_beam_skipping(const SilhouetteView& view, const SkipField& field, const BeamLine& beam, IntervalList in,
                        const CarveRefine& refine, IntervalBuffer& out, LatticeTest dense) {
  // carve_beam_with takes a plain function pointer: carry the field through a thread-local.
  static thread_local const SkipField* current = nullptr;
  static thread_local LatticeTest current_dense = nullptr;
  current = &field;
  current_dense = dense;
  const LatticeTest test = [](const SilhouetteView& v, const BeamLine& b, long first, int count, unsigned char* flags) {
    lattice_test_skipping(v, *current, b, first, count, flags, nullptr, current_dense);
  };
  return carve_beam_with(test, view, beam, in, refine, out);
}

}  // namespace beamgrasp::kernels
