// The lit-pixel search of kernels/stripe.hpp, W bytes at a time with xsimd.
//
// No de-interleaving: three unaligned loads at byte offsets 0, 1 and 2 put, in every lane whose
// byte starts a pixel, that pixel's B, G and R side by side; the other lanes are masked off by a
// phase pattern (one lane in three). R - max(G, B) >= t is formed as the saturated
// (R -sat max(G, B)) -sat (t - 1) != 0, which is exact for unsigned bytes and t >= 1. A vector with
// a lit lane is rescanned by the reference, so the answer is the reference's by construction.
// Include only from files compiled for one ISA.
#pragma once

#include <xsimd/xsimd.hpp>

#include "kernels/stripe.hpp"

namespace beamgrasp::kernels {

struct FirstLitPixelSimd {
  template <class Arch>
  int operator()(Arch, const unsigned char* row, int width, int from, int threshold) const {
    using B = xsimd::batch<unsigned char, Arch>;
    constexpr int W = static_cast<int>(B::size);
    if (from < 0) from = 0;
    if (threshold < 1 || threshold > 255) return first_lit_pixel_ref(row, width, from, threshold);
    // phase[k] is 0xFF where byte k starts a pixel; a vector at byte o uses phase + (o % 3).
    alignas(64) unsigned char phase[W + 2];
    for (int k = 0; k < W + 2; ++k) phase[k] = k % 3 == 0 ? 0xFF : 0;
    const B below(static_cast<unsigned char>(threshold - 1)), zero(static_cast<unsigned char>(0));
    const long bytes = 3L * width;
    long o = 3L * from;
    // Loads reach byte o + 2 + W - 1, which must stay inside the row.
    for (; o + W + 2 <= bytes; o += W) {
      const B b = B::load_unaligned(row + o), g = B::load_unaligned(row + o + 1), r = B::load_unaligned(row + o + 2);
      const B lit = xsimd::ssub(xsimd::ssub(r, xsimd::max(b, g)), below) & B::load_unaligned(phase + o % 3);
      if (xsimd::any(lit != zero)) {
        const int x = first_lit_pixel_ref(row, width, static_cast<int>(o / 3), threshold);
        if (x < width) return x;
      }
    }
    // The tail, from the first pixel starting at byte o or after.
    return first_lit_pixel_ref(row, width, static_cast<int>((o + 2) / 3), threshold);
  }
};

}  // namespace beamgrasp::kernels
