// The SIMD lattice test built for AVX2 (this file alone gets -mavx2 -mfma; FMA is not used:
// -ffp-contract=off keeps the reference's rounding).
#include "kernels/carve_simd.hpp"

namespace beamgrasp::kernels {
using Avx2Fma = xsimd::fma3<xsimd::avx2>;
template void LatticeTestSimd::operator()<Avx2Fma>(Avx2Fma, const SilhouetteView&, const BeamLine&, long, int,
                                                   unsigned char*) const;
void lattice_test_avx2(const SilhouetteView& v, const BeamLine& b, long first, int count, unsigned char* inside) {
  LatticeTestSimd{}(Avx2Fma{}, v, b, first, count, inside);
}
void facet_join_avx2(const double* nx, const double* ny, const double* nz, const double* d, int seed, int first,
                      int count, double cos_tol, double dist_tol, unsigned char* join) {
  FacetJoinSimd{}(Avx2Fma{}, nx, ny, nz, d, seed, first, count, cos_tol, dist_tol, join);
}
}  // namespace beamgrasp::kernels
