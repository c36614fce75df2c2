// II.C Centering the object within the camera's field of view.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/core/camera.hpp"
#include "engine/silhouette/edges.hpp"

namespace beamgrasp {

struct CentreEstimate {
  Eigen::Vector3d centre;     // world, on the table plane (z = 0), mm
  Eigen::Vector2d min_xy;     // extent of the back-projected edge points, mm
  Eigen::Vector2d max_xy;
  int edge_pixels = 0;
};

// The mean of the object's outline points (the outer contour of the filled edge map, II.C's edge
// points without the inner edges) back-projected onto the table (z = 0): where to aim the views.
// nullopt when the image has no edge pixels.
std::optional<CentreEstimate> find_object_centre(const cv::Mat& overview, const CameraModel& cam,
                                                 const Pose& camera_from_world,
                                                 const EdgeSettings& settings = {});

}  // namespace beamgrasp
