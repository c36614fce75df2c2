// The SIMD lattice test built for SSE4.2 (this file alone gets -msse4.2).
#include "kernels/carve_simd.hpp"

namespace beamgrasp::kernels {
template void LatticeTestSimd::operator()<xsimd::sse4_2>(xsimd::sse4_2, const SilhouetteView&, const BeamLine&, long,
                                                         int, unsigned char*) const;
void lattice_test_sse42(const SilhouetteView& v, const BeamLine& b, long first, int count, unsigned char* inside) {
  LatticeTestSimd{}(xsimd::sse4_2{}, v, b, first, count, inside);
}
}  // namespace beamgrasp::kernels
