// The lattice point test of kernels/carve.hpp, W points at a time with xsimd (and, below, the
// facet join test of kernels/facet_group.hpp).
//
// Same arithmetic as the reference, operation for operation (the kernel files are built with
// -ffp-contract=off and no FMA is used), so every flag equals lattice_test_ref's. The projection is
// vectorised; the nearest-pixel lookup in the mask is a scalar gather (masks are bytes). The
// scalar reference finishes the tail (MuJoCo's pattern): lengths 0 .. 2W+1 are tested.
// Include only from files compiled for one ISA: this header pulls in nothing but xsimd and the
// kernel's own plain headers.
#pragma once

#include <xsimd/xsimd.hpp>

#include "kernels/carve.hpp"
#include "kernels/facet_group.hpp"

namespace beamgrasp::kernels {

struct LatticeTestSimd {
  template <class Arch>
  void operator()(Arch, const SilhouetteView& view, const BeamLine& beam, long first, int count,
                  unsigned char* inside) const;
};

template <class Arch>
void LatticeTestSimd::operator()(Arch, const SilhouetteView& view, const BeamLine& beam, long first, int count,
                                 unsigned char* inside) const {
  using B = xsimd::batch<double, Arch>;
  constexpr int W = static_cast<int>(B::size);
  const ProjectionCamera& c = view.camera;
  const B r0(c.R[0]), r1(c.R[1]), r2(c.R[2]), r3(c.R[3]), r4(c.R[4]), r5(c.R[5]), r6(c.R[6]), r7(c.R[7]),
      r8(c.R[8]);
  const B t0(c.t[0]), t1(c.t[1]), t2(c.t[2]);
  const B fx(c.fx), fy(c.fy), cx(c.cx), cy(c.cy), k1(c.k1), k2(c.k2), k3(c.k3), p1(c.p1), p2(c.p2);
  const B one(1.0), two(2.0), min_depth(view.min_depth), big(1e6), neg_big(-1e6);
  const B origin(beam.lattice_origin), step(beam.lattice_step);
  alignas(64) double lane[W], us[W], vs[W], ok[W];
  for (int k = 0; k < W; ++k) lane[k] = static_cast<double>(k);
  const B lanes = B::load_aligned(lane);
  int k = 0;
  for (; k + W <= count; k += W) {
    // s = lattice_origin + double(first + k + lane) * step, exactly as the reference forms it.
    const B index = B(static_cast<double>(first + k)) + lanes;
    const B s = origin + index * step;
    B x(beam.origin[0]), y(beam.origin[1]), z(beam.origin[2]);
    if (beam.axis == 0) x = s;
    else if (beam.axis == 1) y = s;
    else z = s;
    const B px = r0 * x + r1 * y + r2 * z + t0;
    const B py = r3 * x + r4 * y + r5 * z + t1;
    const B pz = r6 * x + r7 * y + r8 * z + t2;
    const B inv_z = one / pz;
    const B xn = px * inv_z, yn = py * inv_z;
    const B rr2 = xn * xn + yn * yn;
    const B rr4 = rr2 * rr2;
    const B rr6 = rr4 * rr2;
    const B radial = one + k1 * rr2 + k2 * rr4 + k3 * rr6;
    const B xd = xn * radial + two * p1 * xn * yn + p2 * (rr2 + two * xn * xn);
    const B yd = yn * radial + p1 * (rr2 + two * yn * yn) + two * p2 * xn * yn;
    const B u = fx * xd + cx, v = fy * yd + cy;
    const auto front = pz > min_depth;
    const auto finite = (u > neg_big) && (u < big) && (v > neg_big) && (v < big);
    xsimd::round(u).store_aligned(us);
    xsimd::round(v).store_aligned(vs);
    xsimd::select(front, xsimd::select(finite, B(1.0), B(2.0)), B(0.0)).store_aligned(ok);
    for (int j = 0; j < W; ++j) {
      unsigned char in = 0;
      if (ok[j] == 1.0) {
        const long iu = static_cast<long>(us[j]), iv = static_cast<long>(vs[j]);
        if (iu < 0 || iv < 0 || iu >= c.width || iv >= c.height) in = view.outside_keep != 0;
        else in = view.mask[iv * static_cast<long>(view.stride) + iu] != 0;
      } else if (ok[j] == 2.0) {
        in = view.outside_keep != 0;
      }
      inside[k + j] = in;
    }
  }
  // The tail: the reference.
  if (k < count) lattice_test_ref(view, beam, first + k, count - k, inside + k);
}


struct FacetJoinSimd {
  template <class Arch>
  void operator()(Arch, const double* nx, const double* ny, const double* nz, const double* offsets, int seed,
                  int first, int count, double cos_tol, double dist_tol, unsigned char* join) const {
    using B = xsimd::batch<double, Arch>;
    constexpr int W = static_cast<int>(B::size);
    const B sx(nx[seed]), sy(ny[seed]), sz(nz[seed]), sd(offsets[seed]), ct(cos_tol), dt(dist_tol);
    alignas(64) double flag[W];
    int k = 0;
    for (; k + W <= count; k += W) {
      const int f = first + k;
      const B c = sx * B::load_unaligned(nx + f) + sy * B::load_unaligned(ny + f) + sz * B::load_unaligned(nz + f);
      const auto ok = (c >= ct) && (xsimd::abs(sd - B::load_unaligned(offsets + f)) < dt);
      xsimd::select(ok, B(1.0), B(0.0)).store_aligned(flag);
      for (int j = 0; j < W; ++j) join[k + j] = flag[j] != 0.0;
    }
    if (k < count) facet_join_ref(nx, ny, nz, offsets, seed, first + k, count - k, cos_tol, dist_tol, join + k);
  }
};

}  // namespace beamgrasp::kernels
