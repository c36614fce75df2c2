#include "kernels/facet_group.hpp"

#include <cmath>

namespace beamgrasp::kernels {

void facet_join_ref(const double* nx, const double* ny, const double* nz, const double* offsets, int seed, int first,
                    int count, double cos_tol, double dist_tol, unsigned char* join) {
  for (int k = 0; k < count; ++k) {
    const int f = first + k;
    const double c = nx[seed] * nx[f] + ny[seed] * ny[f] + nz[seed] * nz[f];
    join[k] = c >= cos_tol && std::fabs(offsets[seed] - offsets[f]) < dist_tol;
  }
}

int group_facets_with(FacetJoinTest test, const double* nx, const double* ny, const double* nz, const double* offsets,
                      int n, double cos_tol, double dist_tol, int* labels) {
  for (int i = 0; i < n; ++i) labels[i] = -1;
  constexpr int kChunk = 512;
  unsigned char join[kChunk];
  int patches = 0;
  for (int seed = 0; seed < n; ++seed) {
    if (labels[seed] >= 0) continue;
    labels[seed] = patches;
    // Every later unlabelled facet that passes the seed's test joins its patch.
    for (int first = seed + 1; first < n; first += kChunk) {
      const int count = n - first < kChunk ? n - first : kChunk;
      test(nx, ny, nz, offsets, seed, first, count, cos_tol, dist_tol, join);
      for (int k = 0; k < count; ++k)
        if (join[k] && labels[first + k] < 0) labels[first + k] = patches;
    }
    ++patches;
  }
  return patches;
}

int group_facets_ref(const double* nx, const double* ny, const double* nz, const double* offsets, int n,
                     double cos_tol, double dist_tol, int* labels) {
  return group_facets_with(facet_join_ref, nx, ny, nz, offsets, n, cos_tol, dist_tol, labels);
}

}  // namespace beamgrasp::kernels
