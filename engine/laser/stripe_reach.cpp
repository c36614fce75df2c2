#include "engine/laser/stripe_reach.hpp"

#include <algorithm>
#include <limits>

#include "engine/core/camera.hpp"

namespace beamgrasp {

std::optional<double> stripe_visible_height(const CameraModel& cam, const Pose& camera_from_world,
                                            const Eigen::Vector4d& plane) {
  const Pose world_from_camera = rigid_inverse(camera_from_world);
  std::optional<double> least;
  for (const double u : {0.0, 0.5 * (cam.width - 1), double(cam.width - 1)}) {
    // The plane meets the column's rays along a line, whose height runs one way down the column:
    // its highest point is at the column's top or bottom pixel.
    std::optional<double> highest;
    for (const int v : {0, cam.height - 1}) {
      const Eigen::Vector3d ray = pixel_ray(cam, u, double(v));
      const double along = plane.head<3>().dot(ray);
      if (std::abs(along) < 1e-12) continue;
      const double t = -plane[3] / along;
      if (t <= 0) continue;
      const double z = transform_point(world_from_camera, t * ray).z();
      highest = std::max(highest.value_or(z), z);
    }
    if (highest) least = std::min(least.value_or(*highest), *highest);
  }
  return least;
}

std::optional<double> sweep_visible_height(const CameraModel& cam, const Laser& laser) {
  std::optional<double> least;
  for (const View& f : laser.frames) {
    const std::optional<double> h = stripe_visible_height(cam, f.camera_from_world, laser.plane_in_camera);
    if (h) least = std::min(least.value_or(*h), *h);
  }
  return least;
}

}  // namespace beamgrasp
