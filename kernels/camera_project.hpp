// Pinhole projection with OpenCV's five-coefficient lens distortion, as cv::projectPoints does it.
//
// Plain data and plain arithmetic (no Eigen, no STL containers), so that SIMD variants built with
// ISA flags can include it. The scalar function is the specification; every variant must match it.
#pragma once

namespace beamgrasp::kernels {

// A camera as the kernels see it: intrinsics and distortion, and the view's rigid pose.
struct ProjectionCamera {
  double fx, fy, cx, cy;       // px
  double k1, k2, p1, p2, k3;   // OpenCV order
  double R[9];                 // camera_from_world rotation, row-major
  double t[3];                 // camera_from_world translation, mm
  int width, height;           // px
};

// The nearest integer, halves away from zero: std::lround's answer for |x| < 2^52, inline (lround
// is a call into libm, and the nearest pixel is taken for every projected point). The truncation
// toward zero is exact, so is x minus it, so the comparison with one half decides exactly.
inline long nearest_int(double x) {
  long t = static_cast<long>(x);
  const double frac = x - static_cast<double>(t);
  if (frac >= 0.5) ++t;
  else if (frac <= -0.5) --t;
  return t;
}

// Maps world point (x, y, z) to camera coordinates.
inline void world_to_camera(const ProjectionCamera& cam, double x, double y, double z, double out[3]) {
  out[0] = cam.R[0] * x + cam.R[1] * y + cam.R[2] * z + cam.t[0];
  out[1] = cam.R[3] * x + cam.R[4] * y + cam.R[5] * z + cam.t[1];
  out[2] = cam.R[6] * x + cam.R[7] * y + cam.R[8] * z + cam.t[2];
}

// Projects a point given in camera coordinates (Z > 0 assumed by the caller) to pixel (u, v).
// Pixel centres are at integer coordinates, (0, 0) the top-left pixel, as in OpenCV.
inline void camera_to_pixel(const ProjectionCamera& cam, const double pc[3], double& u, double& v) {
  const double inv_z = 1.0 / pc[2];
  const double xn = pc[0] * inv_z;
  const double yn = pc[1] * inv_z;
  const double r2 = xn * xn + yn * yn;
  const double r4 = r2 * r2;
  const double r6 = r4 * r2;
  const double radial = 1.0 + cam.k1 * r2 + cam.k2 * r4 + cam.k3 * r6;
  const double xd = xn * radial + 2.0 * cam.p1 * xn * yn + cam.p2 * (r2 + 2.0 * xn * xn);
  const double yd = yn * radial + cam.p1 * (r2 + 2.0 * yn * yn) + 2.0 * cam.p2 * xn * yn;
  u = cam.fx * xd + cam.cx;
  v = cam.fy * yd + cam.cy;
}

// Projects many world points; returns false for a point whose depth is not above min_depth
// (its u, v are then left as NaN). Out arrays are n long.
void project_points_ref(const ProjectionCamera& cam, const double* xyz /* (n x 3), mm */, int n,
                        double min_depth, double* u /* (n), px */, double* v /* (n), px */,
                        bool* in_front /* (n) */);

}  // namespace beamgrasp::kernels
