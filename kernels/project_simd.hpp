// The along-axis projection of kernels/camera_project.hpp, W points at a time with xsimd: the
// operations of world_to_camera and camera_to_pixel in their order (kernel files are built with
// -ffp-contract=off), so every value equals the reference's. The reference finishes the tail.
// Include only from files compiled for one ISA.
#pragma once

#include <xsimd/xsimd.hpp>

#include "kernels/camera_project.hpp"
#include "kernels/lens_simd.hpp"

namespace beamgrasp::kernels {

struct ProjectAlongAxisSimd {
  template <class Arch>
  void operator()(Arch, const ProjectionCamera& c, const double origin[3], int axis, const double* s, int n,
                  double min_depth, double* u, double* v, double* range, unsigned char* in_front) const {
    using B = xsimd::batch<double, Arch>;
    constexpr int W = static_cast<int>(B::size);
    const B r0(c.R[0]), r1(c.R[1]), r2(c.R[2]), r3(c.R[3]), r4(c.R[4]), r5(c.R[5]), r6(c.R[6]), r7(c.R[7]),
        r8(c.R[8]);
    const B t0(c.t[0]), t1(c.t[1]), t2(c.t[2]);
    const LensSimd<B> lens(c);
    const B one(1.0), depth(min_depth);
    alignas(64) double front[W];
    int k = 0;
    for (; k + W <= n; k += W) {
      const B sk = B::load_unaligned(s + k);
      B x(origin[0]), y(origin[1]), z(origin[2]);
      if (axis == 0) x = sk;
      else if (axis == 1) y = sk;
      else z = sk;
      const B px = r0 * x + r1 * y + r2 * z + t0;
      const B py = r3 * x + r4 * y + r5 * z + t1;
      const B pz = r6 * x + r7 * y + r8 * z + t2;
      B uk, vk;
      lens.to_pixel(px, py, pz, uk, vk);
      uk.store_unaligned(u + k);
      vk.store_unaligned(v + k);
      xsimd::sqrt(px * px + py * py + pz * pz).store_unaligned(range + k);
      xsimd::select(pz > depth, one, B(0.0)).store_aligned(front);
      for (int j = 0; j < W; ++j) in_front[k + j] = front[j] != 0.0;
    }
    if (k < n) project_along_axis_ref(c, origin, axis, s + k, n - k, min_depth, u + k, v + k, range + k, in_front + k);
  }
};

}  // namespace beamgrasp::kernels
