// The functions kernels/isa_variant.cpp defines once per instruction set, declared for each set's
// namespace (sse42, avx2, avx512) so that the dispatch table can name them.
#pragma once

#include "kernels/camera_project.hpp"
#include "kernels/carve.hpp"
#include "kernels/contour_carve.hpp"
#include "kernels/undistort.hpp"

#define BEAMGRASP_DECLARE_ISA_VARIANT(ns)                                                                        \
  namespace beamgrasp::kernels::ns {                                                                            \
  void lattice_test(const SilhouetteView& v, const BeamLine& b, long first, int count, unsigned char* inside);   \
  void facet_join(const double* nx, const double* ny, const double* nz, const double* d, int seed, int first,   \
                  int count, double cos_tol, double dist_tol, unsigned char* join);                              \
  int first_lit_pixel(const unsigned char* row, int width, int from, int threshold);                            \
  void project_along_axis(const ProjectionCamera& c, const double origin[3], int axis, const double* s, int n,   \
                          double min_depth, double* u, double* v, double* range, unsigned char* in_front);      \
  void undistort_normalised(const LensTerms& lens, const double* xd, const double* yd, int n, double* x,         \
                            double* y, unsigned char* converged);                                               \
  void pencil_angles(const double e1[3], const double e2[3], const double* x, const double* y, int n,            \
                     double* angle, unsigned char* degenerate);                                                 \
  }

BEAMGRASP_DECLARE_ISA_VARIANT(sse42)
BEAMGRASP_DECLARE_ISA_VARIANT(avx2)
BEAMGRASP_DECLARE_ISA_VARIANT(avx512)
#undef BEAMGRASP_DECLARE_ISA_VARIANT
