// Seeded random carving scenes for the kernel tests: a distorted camera and a mask of random discs.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "engine/core/camera.hpp"

namespace beamgrasp::test {

struct DiscSpread {
  double cx, cy, r_min, r_range;  // px: centres within +-cx, +-cy of the image centre
};

// A default camera with random distortion, then six random discs filled into `mask` (640 x 480),
// drawn from `rng` in that order.
inline CameraModel random_camera_and_discs(std::mt19937& rng, const DiscSpread& d, std::vector<std::uint8_t>& mask) {
  std::uniform_real_distribution<double> u(-1, 1);
  CameraModel cam = default_camera(true);
  cam.dist = {0.2 * u(rng), 0.1 * u(rng), 0.002 * u(rng), 0.002 * u(rng), 0.05 * u(rng)};
  mask.assign(640 * 480, 0);
  for (int b = 0; b < 6; ++b) {
    const double cx = 320 + d.cx * u(rng), cy = 240 + d.cy * u(rng), r = d.r_min + d.r_range * std::abs(u(rng));
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x)
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r) mask[y * 640 + x] = 255;
  }
  return cam;
}

}  // namespace beamgrasp::test
