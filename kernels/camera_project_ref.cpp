#include "kernels/camera_project.hpp"

#include <cmath>

namespace beamgrasp::kernels {

void project_along_axis_ref(const ProjectionCamera& cam, const double origin[3], int axis, const double* s, int n,
                            double min_depth, double* u, double* v, double* range, unsigned char* in_front) {
  for (int k = 0; k < n; ++k) {
    double p[3] = {origin[0], origin[1], origin[2]}, c[3];
    p[axis] = s[k];
    world_to_camera(cam, p[0], p[1], p[2], c);
    in_front[k] = c[2] > min_depth;
    if (!in_front[k]) continue;
    camera_to_pixel(cam, c, u[k], v[k]);
    range[k] = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  }
}

}  // namespace beamgrasp::kernels
