// Every kernel's SIMD variant for one instruction set. This one source is compiled once per set
// (kernels/CMakeLists.txt), each time with that set's flags and two definitions: BEAMGRASP_ISA,
// the namespace the set's functions live in, and BEAMGRASP_ISA_ARCH, its xsimd architecture
// (simdjson's layout: one implementation source, a namespace per instruction set). Only these
// objects get ISA flags; -ffp-contract=off keeps the reference's rounding in all of them.
#include "kernels/carve_simd.hpp"
#include "kernels/isa_variant.hpp"
#include "kernels/pencil_simd.hpp"
#include "kernels/project_simd.hpp"
#include "kernels/stripe_simd.hpp"
#include "kernels/undistort_simd.hpp"

#if !defined(BEAMGRASP_ISA) || !defined(BEAMGRASP_ISA_ARCH)
#error "compile with -DBEAMGRASP_ISA=<namespace> -DBEAMGRASP_ISA_ARCH=<xsimd architecture>"
#endif

namespace beamgrasp::kernels::BEAMGRASP_ISA {

using Arch = BEAMGRASP_ISA_ARCH;

void lattice_test(const SilhouetteView& v, const BeamLine& b, long first, int count, unsigned char* inside) {
  LatticeTestSimd{}(Arch{}, v, b, first, count, inside);
}

void facet_join(const double* nx, const double* ny, const double* nz, const double* d, int seed, int first, int count,
                double cos_tol, double dist_tol, unsigned char* join) {
  FacetJoinSimd{}(Arch{}, nx, ny, nz, d, seed, first, count, cos_tol, dist_tol, join);
}

int first_lit_pixel(const unsigned char* row, int width, int from, int threshold) {
  return FirstLitPixelSimd{}(Arch{}, row, width, from, threshold);
}

void project_along_axis(const ProjectionCamera& c, const double origin[3], int axis, const double* s, int n,
                        double min_depth, double* u, double* v, double* range, unsigned char* in_front) {
  ProjectAlongAxisSimd{}(Arch{}, c, origin, axis, s, n, min_depth, u, v, range, in_front);
}

void undistort_normalised(const LensTerms& lens, const double* xd, const double* yd, int n, double* x, double* y,
                          unsigned char* converged) {
  UndistortSimd{}(Arch{}, lens, xd, yd, n, x, y, converged);
}

void pencil_angles(const double e1[3], const double e2[3], const double* x, const double* y, int n, double* angle,
                   unsigned char* degenerate) {
  PencilAnglesSimd{}(Arch{}, e1, e2, x, y, n, angle, degenerate);
}

}  // namespace beamgrasp::kernels::BEAMGRASP_ISA
