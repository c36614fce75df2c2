// II.F The stripe's lit pixels: the scalar reference (the specification of the SIMD variants).
//
// A pixel of an interleaved 8-bit BGR image is lit when its red dominance R - max(G, B) is at
// least `threshold`. The search is one row at a time, in memory order, so most rows of a laser
// frame (none of whose pixels is lit) cost one streaming pass.
#pragma once

namespace beamgrasp::kernels {

// The first lit pixel of `bgr_row` (width pixels, 3 bytes each) at index `from` or after, or
// `width` when none is. threshold >= 1.
using FirstLitPixel = int (*)(const unsigned char* bgr_row, int width, int from, int threshold);
int first_lit_pixel_ref(const unsigned char* bgr_row, int width, int from, int threshold);

// The red dominance of one pixel, as every variant and the stripe search compute it.
inline int red_dominance(const unsigned char* bgr) {
  const int b = bgr[0], g = bgr[1], r = bgr[2];
  return r - (b > g ? b : g);
}

}  // namespace beamgrasp::kernels
