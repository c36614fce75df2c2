// Every kernel's SIMD variant built for AVX2 with FMA (this file alone gets -mavx2 -mfma;
// -ffp-contract=off keeps the reference's rounding).
#include "kernels/carve_simd.hpp"
#include "kernels/project_simd.hpp"
#include "kernels/stripe_simd.hpp"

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
int first_lit_pixel_avx2(const unsigned char* row, int width, int from, int threshold) {
  return FirstLitPixelSimd{}(Avx2Fma{}, row, width, from, threshold);
}
void project_along_axis_avx2(const ProjectionCamera& c, const double origin[3], int axis, const double* s, int n,
                            double min_depth, double* u, double* v, double* range, unsigned char* in_front) {
  ProjectAlongAxisSimd{}(Avx2Fma{}, c, origin, axis, s, n, min_depth, u, v, range, in_front);
}
}  // namespace beamgrasp::kernels
