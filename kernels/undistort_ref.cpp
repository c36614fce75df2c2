#include "kernels/undistort.hpp"

#include <cmath>

namespace beamgrasp::kernels {

namespace {

bool undistort_one(const LensTerms& l, double xd, double yd, double& x, double& y) {
  x = xd;
  y = yd;
  for (int it = 0; it < 30; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (l.k1 + r2 * (l.k2 + r2 * l.k3));
    const double dradial = l.k1 + r2 * (2.0 * l.k2 + 3.0 * l.k3 * r2);  // d radial / d r2
    const double fx = x * radial + 2.0 * l.p1 * x * y + l.p2 * (r2 + 2.0 * x * x) - xd;
    const double fy = y * radial + l.p1 * (r2 + 2.0 * y * y) + 2.0 * l.p2 * x * y - yd;
    const double jxx = radial + 2.0 * x * x * dradial + 2.0 * l.p1 * y + 6.0 * l.p2 * x;
    const double jxy = 2.0 * x * y * dradial + 2.0 * l.p1 * x + 2.0 * l.p2 * y;
    const double jyy = radial + 2.0 * y * y * dradial + 6.0 * l.p1 * y + 2.0 * l.p2 * x;
    const double det = jxx * jyy - jxy * jxy;
    if (!(std::abs(det) > 1e-12)) return false;
    const double dx = (jyy * fx - jxy * fy) / det, dy = (jxx * fy - jxy * fx) / det;
    x -= dx;
    y -= dy;
    if (!(std::abs(x) < 1e3 && std::abs(y) < 1e3)) return false;
    if (std::abs(dx) + std::abs(dy) < 1e-15 * (1.0 + std::abs(x) + std::abs(y))) return true;
  }
  return false;
}

}  // namespace

void undistort_normalised_ref(const LensTerms& lens, const double* xd, const double* yd, int n, double* x, double* y,
                              unsigned char* converged) {
  for (int i = 0; i < n; ++i) converged[i] = undistort_one(lens, xd[i], yd[i], x[i], y[i]);
}

}  // namespace beamgrasp::kernels
