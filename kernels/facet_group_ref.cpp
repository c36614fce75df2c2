#include "kernels/facet_group.hpp"

#include <cmath>

namespace beamgrasp::kernels {

int group_facets_ref(const double* normals, const double* offsets, int n, double cos_tol, double dist_tol,
                     int* labels) {
  for (int i = 0; i < n; ++i) labels[i] = -1;
  int patches = 0;
  for (int seed = 0; seed < n; ++seed) {
    if (labels[seed] >= 0) continue;
    const double* ns = normals + 3 * seed;
    const double ds = offsets[seed];
    labels[seed] = patches;
    for (int f = seed + 1; f < n; ++f) {
      if (labels[f] >= 0) continue;
      const double* nf = normals + 3 * f;
      const double c = ns[0] * nf[0] + ns[1] * nf[1] + ns[2] * nf[2];
      if (c >= cos_tol && std::fabs(ds - offsets[f]) < dist_tol) labels[f] = patches;
    }
    ++patches;
  }
  return patches;
}

}  // namespace beamgrasp::kernels
