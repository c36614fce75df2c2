// II.D Silhouettes: edges (mean filter, Sobel, threshold), boundary following (findContours) and
// fill (drawContours), with OpenCV.
//
// Beyond the paper: a region enclosed by an inner contour of the edge map stays background when it
// looks like the pad (its median grey within `background_tolerance` of the background's), so a
// through-hole seen in a view can be carved. Every face edge (a chamfer, a plate's rim) also closes
// an inner contour, which is why the grey test is needed. `paper_fill` restores the paper's fill of
// the outer contour.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "engine/capture.hpp"
#include "engine/centering.hpp"

namespace beamgrasp {

struct SilhouetteSettings {
  EdgeSettings edges;
  double background_tolerance = 12.0;  // grey levels
  double min_region_area = 40.0;       // px: smaller outer contours are noise
  bool paper_fill = false;             // fill every outer contour (the paper)
};

struct Silhouette {
  cv::Mat mask;                  // 8-bit, 255 object
  bool touches_border = false;   // the object may be cut off by the image edge
  int holes_kept = 0;            // inner regions left as background
  bool from_capture = false;     // a ready-made mask from the capture was used
};

// Segments one view image. Throws PipelineError naming `view_name` when no object is found.
Silhouette extract_silhouette(const cv::Mat& image, const SilhouetteSettings& s, const std::string& view_name);

// One view's silhouette: its ready-made mask when the capture has one, else segmented from its
// image. Throws PipelineError naming views[index] when it is empty or the image is missing.
Silhouette view_silhouette(const View& view, size_t index, const SilhouetteSettings& s);

// Every view of the capture (view_silhouette of each).
std::vector<Silhouette> extract_silhouettes(const Capture& capture, const SilhouetteSettings& s);

}  // namespace beamgrasp
