// Every kernel's SIMD variant built for AVX-512 (F, CD, DQ, BW; this file alone gets those flags).
#include "kernels/carve_simd.hpp"
#include "kernels/project_simd.hpp"
#include "kernels/stripe_simd.hpp"

namespace beamgrasp::kernels {
template void LatticeTestSimd::operator()<xsimd::avx512bw>(xsimd::avx512bw, const SilhouetteView&, const BeamLine&,
                                                           long, int, unsigned char*) const;
void lattice_test_avx512(const SilhouetteView& v, const BeamLine& b, long first, int count, unsigned char* inside) {
  LatticeTestSimd{}(xsimd::avx512bw{}, v, b, first, count, inside);
}
void facet_join_avx512(const double* nx, const double* ny, const double* nz, const double* d, int seed, int first,
                      int count, double cos_tol, double dist_tol, unsigned char* join) {
  FacetJoinSimd{}(xsimd::avx512bw{}, nx, ny, nz, d, seed, first, count, cos_tol, dist_tol, join);
}
int first_lit_pixel_avx512(const unsigned char* row, int width, int from, int threshold) {
  return FirstLitPixelSimd{}(xsimd::avx512bw{}, row, width, from, threshold);
}
void project_along_axis_avx512(const ProjectionCamera& c, const double origin[3], int axis, const double* s, int n,
                            double min_depth, double* u, double* v, double* range, unsigned char* in_front) {
  ProjectAlongAxisSimd{}(xsimd::avx512bw{}, c, origin, axis, s, n, min_depth, u, v, range, in_front);
}
}  // namespace beamgrasp::kernels
