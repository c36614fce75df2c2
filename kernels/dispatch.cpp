#include "kernels/dispatch.hpp"

#include <cstdlib>
#include <cstring>
#include <string>

#include <xsimd/config/xsimd_cpuid.hpp>

#include "base/error.hpp"
#include "kernels/isa_variant.hpp"

namespace beamgrasp::kernels {

namespace {

// segment_side_test has no SIMD variant: every set uses the reference. A beam tests only the few
// segments of its bin (2-6 on the bundled captures), gathered by index, and the test is about 4%
// of the contour carve's time (perf, BM_Carve/contour_reference_1thread). The per-view
// preparation is what bounds it, and its two hot parts have variants: the end points'
// undistortion (13%) and the pencil angles that bin them (18%, of which the angles are most).
// ContourVariant.EqualsTheReferenceBitForBit holds every set's contour carve to the reference's,
// and PencilAngleVariant each set's angles.
struct Table {
  KernelSet sets[4];
  int count = 0;
  Table() {
    const auto cpu = xsimd::available_architectures();
    if (cpu.avx512f && cpu.avx512cd && cpu.avx512dq && cpu.avx512bw)
      sets[count++] = {"avx512", avx512::lattice_test, avx512::facet_join, avx512::first_lit_pixel,
                       avx512::project_along_axis, segment_side_test_ref, avx512::undistort_normalised,
                       avx512::pencil_angles};
    if (cpu.fma3_avx2)
      sets[count++] = {"avx2", avx2::lattice_test, avx2::facet_join, avx2::first_lit_pixel, avx2::project_along_axis,
                       segment_side_test_ref, avx2::undistort_normalised, avx2::pencil_angles};
    if (cpu.sse4_2)
      sets[count++] = {"sse4.2", sse42::lattice_test, sse42::facet_join, sse42::first_lit_pixel,
                       sse42::project_along_axis, segment_side_test_ref, sse42::undistort_normalised,
                       sse42::pencil_angles};
    sets[count++] = {"reference",          lattice_test_ref,         facet_join_ref,  first_lit_pixel_ref,
                     project_along_axis_ref, segment_side_test_ref, undistort_normalised_ref, pencil_angles_ref};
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
      // Like simdjson's unsupported implementation: a forced variant that cannot run is an error,
      // not a quiet fallback that would make a measurement or a bug report lie.
      std::string names;
      for (int i = 0; i < table().count; ++i) names += std::string(i ? ", " : "") + table().sets[i].name;
      throw Error(ExitStatus::BadInput, std::string("BEAMGRASP_KERNELS: '") + forced +
                                            "' is not a kernel variant this CPU supports (supported: " + names + ")");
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
