// kernels::camera_to_pixel, W points at a time: the lens model written once for every SIMD kernel,
// operation for operation as the scalar function (kernel files are built with -ffp-contract=off),
// so each lane's pixel equals camera_to_pixel's. Include only from files compiled for one ISA.
#pragma once

#include <xsimd/xsimd.hpp>

#include "kernels/camera_project.hpp"

namespace beamgrasp::kernels {

template <class B>
struct LensSimd {
  B fx, fy, cx, cy, k1, k2, k3, p1, p2;
  explicit LensSimd(const ProjectionCamera& c)
      : fx(c.fx), fy(c.fy), cx(c.cx), cy(c.cy), k1(c.k1), k2(c.k2), k3(c.k3), p1(c.p1), p2(c.p2) {}

  // Camera-frame (px, py, pz) to pixel (u, v).
  void to_pixel(const B& px, const B& py, const B& pz, B& u, B& v) const {
    const B one(1.0), two(2.0);
    const B inv_z = one / pz;
    const B xn = px * inv_z, yn = py * inv_z;
    const B rr2 = xn * xn + yn * yn;
    const B rr4 = rr2 * rr2;
    const B rr6 = rr4 * rr2;
    const B radial = one + k1 * rr2 + k2 * rr4 + k3 * rr6;
    const B xd = xn * radial + two * p1 * xn * yn + p2 * (rr2 + two * xn * xn);
    const B yd = yn * radial + p1 * (rr2 + two * yn * yn) + two * p2 * xn * yn;
    u = fx * xd + cx;
    v = fy * yd + cy;
  }
};

}  // namespace beamgrasp::kernels
