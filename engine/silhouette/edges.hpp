// II.C/D step 3: the edge map both the centring and the silhouettes start from. Its own file so
// that the silhouettes (which need the edges) and the centring (which needs the silhouettes' fill)
// do not include each other.
#pragma once

#include <opencv2/core.hpp>

namespace beamgrasp {

struct EdgeSettings {
  int mean_kernel = 5;         // px, mean (box) filter size before Sobel
  double threshold = 5.0;      // grey levels per px (after the mean filter): an edge above this
};

// 8-bit edge map (255 edge): mean filter, Sobel gradient magnitude, threshold (the paper's II.C/D
// step 3). A BGR image is converted to grey first.
cv::Mat detect_edges(const cv::Mat& image, const EdgeSettings& settings = {});

}  // namespace beamgrasp
