// Lens undistortion of normalised image coordinates: the scalar reference, the specification its
// SIMD variants must match bit for bit.
//
// Why. Every boundary end point of every view's silhouette is undistorted before the contour carve
// can cross beams with it (engine/carve/view_contour.cpp), and so is every laser peak: 9.5% of the
// contour carve's time was this Newton iteration, one point at a time (perf,
// BM_Carve/contour_reference_1thread).
//
// The lens is kernels::camera_to_pixel's (OpenCV's k1 k2 p1 p2 k3 on normalised coordinates).
// Newton's method from the distorted point: converges to rounding in 3-5 steps where OpenCV's
// fixed-point iteration, asked for 1e-12 px, runs its 100 iterations. A point where the Jacobian
// is singular, the iterate runs past 1e3, or 30 steps do not converge is left to the caller
// (converged[i] = 0; engine/core/camera.cpp hands those to cv::undistortPoints).
#pragma once

namespace beamgrasp::kernels {

struct LensTerms {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
};

// (xd[i], yd[i]) distorted normalised coordinates to undistorted (x[i], y[i]), i < n; converged[i]
// says whether Newton converged (x[i], y[i] are then set; otherwise unspecified).
using UndistortNormalised = void (*)(const LensTerms& lens, const double* xd, const double* yd, int n, double* x,
                                     double* y, unsigned char* converged);
void undistort_normalised_ref(const LensTerms& lens, const double* xd, const double* yd, int n, double* x, double* y,
                              unsigned char* converged);

}  // namespace beamgrasp::kernels
