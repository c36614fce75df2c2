#include "kernels/dispatch.hpp"

#include <cstdlib>
#include <cstring>

#include <xsimd/config/xsimd_cpuid.hpp>

namespace beamgrasp::kernels {

void lattice_test_sse42(const SilhouetteView&, const BeamLine&, long, int, unsigned char*);
void lattice_test_avx2(const SilhouetteView&, const BeamLine&, long, int, unsigned char*);
void lattice_test_avx512(const SilhouetteView&, const BeamLine&, long, int, unsigned char*);
#define BEAMGRASP_FACET_JOIN(name)                                                                         \
  void name(const double*, const double*, const double*, const double*, int, int, int, double, double, \
            unsigned char*)
BEAMGRASP_FACET_JOIN(facet_join_sse42);
BEAMGRASP_FACET_JOIN(facet_join_avx2);
BEAMGRASP_FACET_JOIN(facet_join_avx512);
#undef BEAMGRASP_FACET_JOIN
int first_lit_pixel_sse42(const unsigned char*, int, int, int);
int first_lit_pixel_avx2(const unsigned char*, int, int, int);
int first_lit_pixel_avx512(const unsigned char*, int, int, int);
#define BEAMGRASP_PROJECT_ALONG_AXIS(name) \
  void name(const ProjectionCamera&, const double*, int, const double*, int, double, double*, double*, double*, unsigned char*)
BEAMGRASP_PROJECT_ALONG_AXIS(project_along_axis_sse42);
BEAMGRASP_PROJECT_ALONG_AXIS(project_along_axis_avx2);
BEAMGRASP_PROJECT_ALONG_AXIS(project_along_axis_avx512);
#undef BEAMGRASP_PROJECT_ALONG_AXIS

namespace {

// segment_side_test has no SIMD variant yet: every set uses the reference. A beam tests only the
// few segments of its bin (2-6 on the bundled captures), and the test is about 3% of the contour
// carve's time (perf, BM_Carve/contour_reference_1thread); the per-view preparation (boundary
// scan, undistortion, binning) is what bounds it. ContourVariant.EqualsTheReferenceBitForBit holds
// any variant put here to the reference.
struct Table {
  KernelSet sets[4];
  int count = 0;
  Table() {
    const auto cpu = xsimd::available_architectures();
    if (cpu.avx512f && cpu.avx512cd && cpu.avx512dq && cpu.avx512bw)
      sets[count++] = {"avx512", lattice_test_avx512, facet_join_avx512, first_lit_pixel_avx512,
                       project_along_axis_avx512, segment_side_test_ref};
    if (cpu.fma3_avx2)
      sets[count++] = {"avx2", lattice_test_avx2, facet_join_avx2, first_lit_pixel_avx2, project_along_axis_avx2, segment_side_test_ref};
    if (cpu.sse4_2)
      sets[count++] = {"sse4.2", lattice_test_sse42, facet_join_sse42, first_lit_pixel_sse42,
                       project_along_axis_sse42, segment_side_test_ref};
    sets[count++] = {"reference", lattice_test_ref, facet_join_ref, first_lit_pixel_ref, project_along_axis_ref, segment_side_test_ref};
  }
};

const Table& table() {
  static const Table t;
  return t;
}

const char* g_note = "";

}  // namespace

int supported_kernel_sets(const KernelSet** out) {
  *out = table().sets;
  return table().count;
}

const KernelSet* find_kernel_set(const char* name) {
  for (int i = 0; i < table().count; ++i)
    if (std::strcmp(table().sets[i].name, name) == 0) return &table().sets[i];
  return nullptr;
}

const KernelSet& active_kernels() {
  static const KernelSet* active = [] {
    const char* forced = std::getenv("BEAMGRASP_KERNELS");
    if (forced && *forced) {
      if (const KernelSet* k = find_kernel_set(forced)) {
        g_note = "forced by BEAMGRASP_KERNELS";
        return k;
      }
      g_note = "BEAMGRASP_KERNELS names no variant this CPU supports; using the best";
    }
    return &table().sets[0];
  }();
  return *active;
}

const char* active_kernels_note() {
  active_kernels();
  return g_note;
}

}  // namespace beamgrasp::kernels
