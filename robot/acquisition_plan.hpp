// Where the camera goes (II.C, II.D, II.F): the overview, the nine silhouette views and the laser
// sweep, as camera poses in the world. The simulated capture and the robot's acquisition sequence
// both take their poses from here.
#pragma once

#include <vector>

#include "engine/core/capture.hpp"
#include "engine/core/pose.hpp"

namespace beamgrasp::robot {

struct AcquisitionPlan {
  double overview_height = 450.0;   // mm above the table, looking straight down
  double overview_x = 0, overview_y = 0;  // mm: the table point it looks down on (world)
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

// The plan the arm flies: every pose within the F3-like arm's reach and wrist limits from the rig's
// table placement. The circle views are tilted 30 degrees from vertical (elevation 60) instead of
// 45, and the laser sweep looks back towards the base from beyond the stripe (the free-flying
// default's camera would sit too close to the base for the wrist to bend back). The bundled
// captures were rendered with the free-flying defaults.
AcquisitionPlan arm_acquisition_plan();

// The plan for several objects on the table, within a disc disc_mm wide about disc_centre (world):
// the overview over the disc, the beam volume's cube widened to hold it, and the views drawn back
// and up to see the whole cube.
AcquisitionPlan widened_for_scene(const AcquisitionPlan& plan, double disc_mm, const Eigen::Vector2d& disc_centre);

Pose overview_pose(const AcquisitionPlan& plan);
// The nine II.D camera poses around `centre` (world): straight down first, then the circle.
std::vector<Pose> view_poses(const AcquisitionPlan& plan, const Eigen::Vector3d& centre);
// Circle view k (0 .. azimuths - 1) at another elevation and range: where an arm that cannot reach
// the planned one may look from instead.
Pose circle_view_pose(const AcquisitionPlan& plan, const Eigen::Vector3d& centre, size_t k, double elevation_deg,
                      double range);
// The beam volume's cube (plan.workspace_size) standing on the table around `centre`.
Workspace workspace_around(const AcquisitionPlan& plan, const Eigen::Vector3d& centre);
// The laser sweep's camera pose when the light plane sits at world x = x_plane.
Pose laser_scan_pose(const AcquisitionPlan& plan, double x_plane, double y_centre);

}  // namespace beamgrasp::robot
