// Run-time choice of kernel variants (simdjson's pattern): each instruction set is one entry,
// listed best first; the first the CPU supports wins; BEAMGRASP_KERNELS forces one by name
// ("reference", "sse4.2", "avx2", "avx512").
#pragma once

#include "kernels/carve.hpp"
#include "kernels/contour_carve.hpp"
#include "kernels/undistort.hpp"
#include "kernels/facet_group.hpp"
#include "kernels/stripe.hpp"

namespace beamgrasp::kernels {

struct KernelSet {
  const char* name;
  LatticeTest lattice_test;
  FacetJoinTest facet_join;
  FirstLitPixel first_lit_pixel;
  ProjectAlongAxis project_along_axis;
  SegmentSideTest segment_side_test;
  UndistortNormalised undistort_normalised;
  PencilAngles pencil_angles;
};

// Every variant this CPU can run, best first, the reference last.
int supported_kernel_sets(const KernelSet** out);  // returns the count; *out points at a static table

// The active set: BEAMGRASP_KERNELS when it names a supported variant, else the best supported.
// An unknown or unsupported name throws Error (exit status 1) naming BEAMGRASP_KERNELS and the
// supported variants.
const KernelSet& active_kernels();
const char* active_kernels_note();

// Finds a supported set by name; nullptr when unknown or unsupported here.
const KernelSet* find_kernel_set(const char* name);

}  // namespace beamgrasp::kernels
