#include "kernels/camera_project.hpp"

#include <limits>

namespace beamgrasp::kernels {

void project_points_ref(const ProjectionCamera& cam, const double* xyz, int n, double min_depth,
                        double* u, double* v, bool* in_front) {
  for (int i = 0; i < n; ++i) {
    double pc[3];
    world_to_camera(cam, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], pc);
    in_front[i] = pc[2] > min_depth;
    if (in_front[i]) {
      camera_to_pixel(cam, pc, u[i], v[i]);
    } else {
      u[i] = v[i] = std::numeric_limits<double>::quiet_NaN();
    }
  }
}

}  // namespace beamgrasp::kernels
