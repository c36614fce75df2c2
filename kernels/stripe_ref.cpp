#include "kernels/stripe.hpp"

namespace beamgrasp::kernels {

int first_lit_pixel_ref(const unsigned char* bgr_row, int width, int from, int threshold) {
  for (int x = from < 0 ? 0 : from; x < width; ++x)
    if (red_dominance(bgr_row + 3 * x) >= threshold) return x;
  return width;
}

}  // namespace beamgrasp::kernels
