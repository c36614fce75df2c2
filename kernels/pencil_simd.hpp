// kernels/contour_carve.hpp's pencil angles, W points at a time with xsimd: the reference's
// operations in its order (kernel files are built with -ffp-contract=off), its branches as
// selects, so every output equals the reference's. The reference finishes the tail.
// Include only from files compiled for one ISA.
#pragma once

#include <xsimd/xsimd.hpp>

#include "kernels/contour_carve.hpp"

namespace beamgrasp::kernels {

struct PencilAnglesSimd {
  template <class Arch>
  void operator()(Arch, const double e1[3], const double e2[3], const double* x_in, const double* y_in, int n,
                  double* angle_out, unsigned char* degenerate) const {
    using B = xsimd::batch<double, Arch>;
    constexpr int W = static_cast<int>(B::size);
    const B e10(e1[0]), e11(e1[1]), e12(e1[2]), e20(e2[0]), e21(e2[1]), e22(e2[2]);
    const B zero(0.0), two(2.0), tiny(1e-12);
    alignas(64) double flat[W];
    int i = 0;
    for (; i + W <= n; i += W) {
      const B x = B::load_unaligned(x_in + i), y = B::load_unaligned(y_in + i);
      const B a = x * e10 + y * e11 + e12;
      const B b = x * e20 + y * e21 + e22;
      const B m = xsimd::abs(a) + xsimd::abs(b);
      // pencil_angle: 0 unless m > 0; b / m for a >= 0; 2 - b / m or -2 - b / m behind e1.
      const B r = b / m;
      const B behind = xsimd::select(b >= zero, two - r, -two - r);
      const B angle = xsimd::select(m > zero, xsimd::select(a >= zero, r, behind), zero);
      angle.store_unaligned(angle_out + i);
      xsimd::select(m > tiny, zero, B(1.0)).store_aligned(flat);
      for (int k = 0; k < W; ++k) degenerate[i + k] = flat[k] != 0.0;
    }
    pencil_angles_ref(e1, e2, x_in + i, y_in + i, n - i, angle_out + i, degenerate + i);
  }
};

}  // namespace beamgrasp::kernels
