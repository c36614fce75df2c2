// The simulated rig: the paper's acquisition plan (II.C centering, II.D nine views, II.F laser
// sweep) rendered with Embree into a capture, with ground truth under truth/.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "engine/capture.hpp"
#include "engine/mesh.hpp"
#include "robot/sim/renderer.hpp"

namespace beamgrasp::sim {

struct AcquisitionPlan {
  double overview_height = 450.0;   // mm above the world origin, looking straight down
  double view_range = 300.0;        // mm from the camera centre to the object centre
  double elevation_deg = 45.0;      // of the 8 circle views
  std::vector<double> azimuths_deg{-110, -80, -50, -20, 10, 40, 70, 100};
  double target_height = 8.0;       // mm: the object centre's assumed height above the table
  double workspace_size = 120.0;    // mm: the beam volume's cube
  // Laser sweep: the camera looks down at the stripe from behind (scan_offset along -x) while the
  // laser, above the stripe on the wrist, casts a vertical plane parallel to world Y-Z.
  double laser_spacing = 1.0;       // mm between frames along world X
  double laser_margin = 10.0;       // mm beyond the centering image's edge extent
  double scan_height = 260.0;       // mm: camera and laser above the table while scanning
  double scan_offset = 120.0;       // mm: camera behind the laser plane, along -x
};

struct SimRigSettings {
  AcquisitionPlan plan;
  bool lens_distortion = true;
  RenderSettings render;            // noise and seed of the silhouette views
  double laser_noise_sigma = 0.0;   // grey levels in the laser frames (none keeps PNGs small)
  bool centre_on_object = true;     // aim the views with the II.C centering step
  Pose robot_from_world = Pose::Identity();
  std::function<void(const std::string& stage, int done, int total)> progress;
};

// The rig's fixed calibration: where the table sits in the robot's base frame.
Pose default_robot_from_world();

struct SimCapture {
  Capture capture;                  // images decoded in memory
  TriangleMesh object_mesh;         // truth, object coordinates
  std::vector<cv::Mat> true_masks;  // truth, one per view
};

SimCapture simulate_capture(const TriangleMesh& object, const Pose& world_from_object,
                            const SimRigSettings& settings);

// Writes the capture (atomically) with truth/object.ply and truth/masks/NN.png.
void write_sim_capture(const SimCapture& sim, const std::filesystem::path& folder);

// The laser sweep's camera pose when the light plane sits at world x = x_plane.
Pose laser_scan_pose(const AcquisitionPlan& plan, double x_plane, double y_centre);

}  // namespace beamgrasp::sim
