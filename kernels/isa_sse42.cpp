// Every kernel's SIMD variant built for SSE4.2 (this file alone gets -msse4.2).
#include "kernels/carve_simd.hpp"
#include "kernels/project_simd.hpp"
#include "kernels/stripe_simd.hpp"

namespace beamgrasp::kernels {
template void LatticeTestSimd::operator()<xsimd::sse4_2>(xsimd::sse4_2, const SilhouetteView&, const BeamLine&, long,
                                                         int, unsigned char*) const;
void lattice_test_sse42(const SilhouetteView& v, const BeamLine& b, long first, int count, unsigned char* inside) {
  LatticeTestSimd{}(xsimd::sse4_2{}, v, b, first, count, inside);
}
void facet_join_sse42(const double* nx, const double* ny, const double* nz, const double* d, int seed, int first,
                      int count, double cos_tol, double dist_tol, unsigned char* join) {
  FacetJoinSimd{}(xsimd::sse4_2{}, nx, ny, nz, d, seed, first, count, cos_tol, dist_tol, join);
}
int first_lit_pixel_sse42(const unsigned char* row, int width, int from, int threshold) {
  return FirstLitPixelSimd{}(xsimd::sse4_2{}, row, width, from, threshold);
}
void project_along_axis_sse42(const ProjectionCamera& c, const double origin[3], int axis, const double* s, int n,
                            double min_depth, double* u, double* v, double* range, unsigned char* in_front) {
  ProjectAlongAxisSimd{}(xsimd::sse4_2{}, c, origin, axis, s, n, min_depth, u, v, range, in_front);
}
}  // namespace beamgrasp::kernels
