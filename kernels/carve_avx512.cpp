// The SIMD lattice test built for AVX-512 (F, CD, DQ, BW; this file alone gets those flags).
#include "kernels/carve_simd.hpp"

namespace beamgrasp::kernels {
template void LatticeTestSimd::operator()<xsimd::avx512bw>(xsimd::avx512bw, const SilhouetteView&, const BeamLine&,
                                                           long, int, unsigned char*) const;
void lattice_test_avx512(const SilhouetteView& v, const BeamLine& b, long first, int count, unsigned char* inside) {
  LatticeTestSimd{}(xsimd::avx512bw{}, v, b, first, count, inside);
}
}  // namespace beamgrasp::kernels
