// The simulated rig's camera: Embree ray casting of the table, the black pad and the object, with
// Lambertian plus a little specular shading from an LED beside the lens, lens distortion, seeded
// sensor noise, and the wrist line laser's stripe (laser shadowing and camera occlusion honoured).
#pragma once

#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "engine/core/camera.hpp"
#include "engine/core/mesh.hpp"
#include "engine/core/raycast.hpp"
#include "robot/rig_calibration.hpp"

namespace beamgrasp::sim {

struct Surface {
  double albedo;       // grey reflectance for the LED
  double red_albedo;   // reflectance for the red laser
  double specular;     // Blinn-Phong weight
  double shininess;
};

struct RenderSettings {
  int supersample = 2;                     // per axis: 2 means 4 rays a pixel
  double noise_sigma = 2.0;                // grey levels, Gaussian, seeded
  unsigned seed = 1;
  double led_gain = 1.0;                   // 1 lights a 0.6-albedo face at 300 mm to ~170
  Eigen::Vector3d led_in_camera{35, 0, 0}; // mm: the LED sits beside the lens
};

struct LaserSettings {
  Eigen::Vector4d plane_in_camera;   // n, d with |n| = 1
  Eigen::Vector3d origin_in_camera;  // mm
  double sheet_sigma_mm = 0.3;       // Gaussian thickness of the light sheet
  double gain = 260.0;               // grey levels on a red-albedo-1 surface facing the laser
};

// A printed checkerboard lying on the pad for calibration (the frame is BoardSpec's). The square
// outside the first corner is black, the one beside it white, which fixes the corner order.
struct Checkerboard {
  robot::BoardSpec spec;
  double white_border = 15.0;         // mm of white paper around the squares
  // 0 black, 1 white, -1 off the paper.
  int colour_at(double x, double y) const;
};

class SimScene {
 public:
  // `object_in_world`: the object mesh already placed by its world_from_object pose (may be empty),
  // with an optional checkerboard on the pad.
  explicit SimScene(const TriangleMesh& object_in_world, std::optional<Checkerboard> board = {});

  // 8-bit grey image under the LED.
  cv::Mat render_gray(const CameraModel& cam, const Pose& camera_from_world, const RenderSettings& s) const;
  // The LED-lit radiance (before the 255 * 0.9 scale) of a primary hit along `dir` (any length).
  double led_radiance(const Eigen::Vector3d& eye, const Eigen::Vector3d& dir, const RayHit& h,
                      const Eigen::Vector3d& led, const RenderSettings& s) const;
  // 8-bit BGR laser frame: the LED-lit scene, dimmed, in grey, plus the red stripe.
  cv::Mat render_laser(const CameraModel& cam, const Pose& camera_from_world, const LaserSettings& laser,
                       const RenderSettings& s) const;

  // 8-bit mask, 255 where the pixel centre's ray first meets the object (ground truth).
  cv::Mat render_mask(const CameraModel& cam, const Pose& camera_from_world) const;

  const RayScene& rays() const { return rays_; }

  static constexpr int kObjectTag = 1, kPadTag = 2, kTableTag = 3;

 private:
  const std::vector<Eigen::Vector3f>& ray_grid(const CameraModel& cam, int supersample) const;
  // The surface under a hit: the board's paper and ink where the board lies, else the tag's.
  const Surface& surface_at(int tag, const Eigen::Vector3d& p) const;

  RayScene rays_{BuildQuality::High};  // millions of rays per capture
  Surface surfaces_[4];
  std::optional<Checkerboard> board_;
  Surface paper_{0.80, 0.80, 0.02, 10.0}, ink_{0.05, 0.25, 0.02, 10.0};
  struct RayGrid {
    CameraModel camera;
    int supersample = 0;
    std::vector<Eigen::Vector3f> rays;  // (h*ss x w*ss), unit, camera frame
  };
  mutable std::vector<RayGrid> grids_;  // undistorting every sample is costly: keep each grid
};

}  // namespace beamgrasp::sim
