// kernels/undistort.hpp's Newton iteration, W points at a time with xsimd: each lane runs the
// reference's operations in their order (kernel files are built with -ffp-contract=off) and stops
// where the reference would (a lane that converges or fails keeps its values while the others go
// on), so every output equals the reference's. The reference finishes the tail.
// Include only from files compiled for one ISA.
#pragma once

#include <xsimd/xsimd.hpp>

#include "kernels/undistort.hpp"

namespace beamgrasp::kernels {

struct UndistortSimd {
  template <class Arch>
  void operator()(Arch, const LensTerms& l, const double* xd_in, const double* yd_in, int n, double* x_out,
                  double* y_out, unsigned char* converged) const {
    using B = xsimd::batch<double, Arch>;
    using M = xsimd::batch_bool<double, Arch>;
    constexpr int W = static_cast<int>(B::size);
    const B k1(l.k1), k2(l.k2), p1(l.p1), p2(l.p2), k3(l.k3);
    const B one(1.0), two(2.0), three(3.0), six(6.0), tiny_det(1e-12), far(1e3), eps(1e-15);
    alignas(64) double ok_lanes[W];
    int i = 0;
    for (; i + W <= n; i += W) {
      const B xd = B::load_unaligned(xd_in + i), yd = B::load_unaligned(yd_in + i);
      B x = xd, y = yd;
      M running(true), ok(false);
      for (int it = 0; it < 30 && xsimd::any(running); ++it) {
        const B r2 = x * x + y * y;
        const B radial = one + r2 * (k1 + r2 * (k2 + r2 * k3));
        const B dradial = k1 + r2 * (two * k2 + three * k3 * r2);
        const B fx = x * radial + two * p1 * x * y + p2 * (r2 + two * x * x) - xd;
        const B fy = y * radial + p1 * (r2 + two * y * y) + two * p2 * x * y - yd;
        const B jxx = radial + two * x * x * dradial + two * p1 * y + six * p2 * x;
        const B jxy = two * x * y * dradial + two * p1 * x + two * p2 * y;
        const B jyy = radial + two * y * y * dradial + six * p1 * y + two * p2 * x;
        const B det = jxx * jyy - jxy * jxy;
        const M singular = !(xsimd::abs(det) > tiny_det);
        running = running & !singular;  // failed: stops, not converged
        const B dx = (jyy * fx - jxy * fy) / det, dy = (jxx * fy - jxy * fx) / det;
        x = xsimd::select(running, x - dx, x);
        y = xsimd::select(running, y - dy, y);
        const M escaped = !(xsimd::abs(x) < far & xsimd::abs(y) < far);
        running = running & !escaped;
        const M done = running & (xsimd::abs(dx) + xsimd::abs(dy) < eps * (one + xsimd::abs(x) + xsimd::abs(y)));
        ok = ok | done;
        running = running & !done;
      }
      x.store_unaligned(x_out + i);
      y.store_unaligned(y_out + i);
      xsimd::select(ok, one, B(0.0)).store_aligned(ok_lanes);
      for (int k = 0; k < W; ++k) converged[i + k] = ok_lanes[k] != 0.0;
    }
    undistort_normalised_ref(l, xd_in + i, yd_in + i, n - i, x_out + i, y_out + i, converged + i);
  }
};

}  // namespace beamgrasp::kernels
