// II.C Centering the object within the camera's field of view.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/camera.hpp"

namespace beamgrasp {

struct EdgeSettings {
  int mean_kernel = 5;         // px, mean (box) filter size before Sobel
  double threshold = 5.0;      // grey levels per px (after the mean filter): an edge above this
};

// 8-bit edge map (255 edge): mean filter, Sobel gradient magnitude, threshold (the paper's II.C/D
// step 3). A BGR image is converted to grey first.
cv::Mat detect_edges(const cv::Mat& image, const EdgeSettings& settings = {});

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
