// II.F Structured light: the red line in each laser frame, triangulated through the light plane.
//
// Departures from the paper: a sub-pixel peak per image column (weighted centre of mass of the red
// dominance R - max(G, B) over each run above threshold) instead of a thresholded line; several
// runs per column are kept (a hole or a step shows the stripe twice); table points are kept apart
// as evidence of free space instead of being thrown away.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/core/capture.hpp"
#include "kernels/stripe.hpp"

namespace beamgrasp {

// Limits on lit stripe peaks, refused as bad input (InputError) as they are found: a line laser
// lights a column once (twice or three times at a step or a hole), so a frame with more than 8 a
// column on average is not a laser line (a red scene, stripes), and a whole capture's points are
// bounded too (each kept point costs about 250 bytes through the model).
inline constexpr int kMaxLaserPeaksPerColumn = 8;
inline constexpr std::int64_t kMaxLaserPoints = 2'000'000;

// InputError naming laser frame `frame` (`file`) when its `peaks` are over the per-frame limit for
// an image `width` columns wide.
void check_frame_peaks(size_t peaks, int width, size_t frame, const std::string& file);

struct LaserExtractSettings {
  int red_threshold = 20;          // grey levels of R - max(G, B) for a pixel to be lit
  double table_tolerance = 1.0;    // mm: points with z below this are on the table
  int max_run = 12;                // px: longer runs (a flare, a reflection) are rejected
};

struct StripePeak {
  double u, v;                     // px, distorted image coordinates
  double strength;                 // peak red dominance, grey levels
  int v_first, v_last;             // the lit run's rows in this column (dominance >= threshold / 4)
};

// The stripe's sub-pixel peaks of an 8-bit BGR image, column by column (several per column
// possible), in column order and, within a column, top to bottom. The lit pixels are found row by
// row (the image's memory order) with the active kernel set's lit-pixel search, then only the
// columns that have any are visited.
std::vector<StripePeak> find_stripe_peaks(const cv::Mat& bgr, const LaserExtractSettings& s = {});
// The same with a given lit-pixel search (a kernel variant): identical peaks for every variant.
std::vector<StripePeak> find_stripe_peaks_with(kernels::FirstLitPixel first_lit, const cv::Mat& bgr,
                                               const LaserExtractSettings& s = {});
// The specification find_stripe_peaks must match peak for peak: the plain column-by-column scan.
std::vector<StripePeak> find_stripe_peaks_ref(const cv::Mat& bgr, const LaserExtractSettings& s = {});

struct LaserPoint {
  Eigen::Vector3d world;           // mm
  Eigen::Vector3d camera_centre;   // mm, world: the line of sight's start
  int frame;                       // index into capture.laser.frames
  float u, v;                      // px: the stripe peak it came from
  int v_first, v_last;             // px: its lit run's rows
};

struct LaserSurface {
  std::vector<LaserPoint> surface;  // on the object
  std::vector<LaserPoint> table;    // on the table (z < table_tolerance): free space above them
};

// Triangulates every frame of the capture's laser sweep. Throws PipelineError when the light plane
// passes through the camera centre (every ray parallel to it: the calibration is wrong).
LaserSurface extract_laser_surface(const Capture& capture, const LaserExtractSettings& s = {});

// Triangulates the peaks of one frame; appends to `out`.
void triangulate_frame(const std::vector<StripePeak>& peaks, const CameraModel& cam,
                       const Eigen::Vector4d& plane_in_camera, const Pose& camera_from_world, int frame,
                       double table_tolerance, LaserSurface& out);

}  // namespace beamgrasp
