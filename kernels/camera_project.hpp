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

// The points of a line along world axis `axis` (the point `origin` with that coordinate replaced by
// s[k], k < n) in one camera, each exactly as world_to_camera then camera_to_pixel form it:
// in_front[k] = (camera-frame z > min_depth); where in front, u[k], v[k] (px) and range[k] = the
// camera-frame point's length sqrt((x^2 + y^2) + z^2); elsewhere u, v, range are unspecified.
// SIMD variants must give exactly these values (same operations, same order, no contraction).
using ProjectAlongAxis = void (*)(const ProjectionCamera& cam, const double origin[3], int axis, const double* s,
                                  int n, double min_depth, double* u, double* v, double* range,
                                  unsigned char* in_front);
void project_along_axis_ref(const ProjectionCamera& cam, const double origin[3], int axis, const double* s, int n,
                            double min_depth, double* u, double* v, double* range, unsigned char* in_front);

}  // namespace beamgrasp::kernels
