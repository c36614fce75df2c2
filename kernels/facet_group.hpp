// III.A The paper's greedy, seeded grouping of facets into nearly flat patches: the scalar
// reference (the specification of the SIMD variants).
//
// Method (the paper's steps 4-10): take the first unlabelled facet as the seed of a new patch; add
// every unlabelled facet whose unit normal is within the flatness tolerance of the seed's
// (n_seed . n_f >= cos_tol) and whose plane offset differs from the seed's by less than the distance
// tolerance (|d_seed - d_f| < dist_tol, with d = n . p the plane's distance from the origin); repeat
// with the next unlabelled facet until every facet has a label. Labels are 0, 1, ... in seed order.
// Facets are compared with the seed only (not with each other), so the result does not depend on
// the order facets are tested in, only on the seed order (facet index order).
// Departure from the paper: none here; the engine's default grows patches across neighbouring
// facets instead (engine/grasp/patches.cpp), because two coplanar but separate faces form one patch here.
#pragma once

namespace beamgrasp::kernels {

// nx, ny, nz: (n) the unit normals' components; offsets: (n) mm; labels: (n) out. Returns the number
// of patches.
int group_facets_ref(const double* nx, const double* ny, const double* nz, const double* offsets, int n,
                     double cos_tol, double dist_tol, int* labels);

// The join test of one seed against facets first .. first + count - 1:
// join[k] = (ns . n_f >= cos_tol && |d_seed - d_f| < dist_tol), the dot product formed as
// ((nsx * nx + nsy * ny) + nsz * nz). SIMD variants must give exactly these flags.
using FacetJoinTest = void (*)(const double* nx, const double* ny, const double* nz, const double* offsets,
                               int seed, int first, int count, double cos_tol, double dist_tol, unsigned char* join);
void facet_join_ref(const double* nx, const double* ny, const double* nz, const double* offsets, int seed, int first,
                    int count, double cos_tol, double dist_tol, unsigned char* join);

// group_facets_ref with the join test evaluated by `test` (a SIMD variant); identical labels.
int group_facets_with(FacetJoinTest test, const double* nx, const double* ny, const double* nz, const double* offsets,
                      int n, double cos_tol, double dist_tol, int* labels);

}  // namespace beamgrasp::kernels
