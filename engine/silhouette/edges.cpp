#include "engine/silhouette/edges.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace beamgrasp {

cv::Mat detect_edges(const cv::Mat& image, const EdgeSettings& s) {
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else grey = image;
  cv::Mat smooth, gx, gy;
  cv::blur(grey, smooth, cv::Size(s.mean_kernel, s.mean_kernel));
  // Both 3x3 Sobel derivatives in one pass: exactly cv::Sobel(smooth, g, CV_16S, 1, 0, 3) and
  // (0, 1, 3), with the same default border, for one read of the image.
  cv::spatialGradient(smooth, gx, gy, 3);
  // An edge where the gradient's magnitude, in float, exceeds 4 x threshold (the 3x3 Sobel weighs
  // a unit step by 4: back to grey levels per pixel). The gradients of an 8-bit image are integers
  // (|g| <= 1020), so the squared magnitude n = gx^2 + gy^2 is an exact integer and sqrtf(n) is
  // monotonic in it: the test is n >= n0, the least n whose float root exceeds the threshold. The
  // same edges as the float magnitude and threshold, without either float image or a root.
  const float limit = float(4.0 * s.threshold);
  int n0 = 0;
  if (std::isnan(limit)) {
    n0 = std::numeric_limits<int>::max();
  } else if (double(limit) * limit > 4.2e6) {
    n0 = std::numeric_limits<int>::max();  // beyond any gradient: 2 x 1020^2 < 4.2e6
  } else if (limit >= 0) {
    n0 = std::max(0, int(std::floor(double(limit) * limit)) - 2);
    while (!(std::sqrt(float(n0)) > limit)) ++n0;
  }
  cv::Mat edges(grey.size(), CV_8U);
  for (int y = 0; y < grey.rows; ++y) {
    const int16_t* a = gx.ptr<int16_t>(y);
    const int16_t* b = gy.ptr<int16_t>(y);
    uint8_t* e = edges.ptr<uint8_t>(y);
    // All-ones where n >= n0: written as a mask so that the compiler vectorises the row.
    for (int x = 0; x < grey.cols; ++x) e[x] = uint8_t(-int32_t(int32_t(a[x]) * a[x] + int32_t(b[x]) * b[x] >= n0));
  }
  return edges;
}

}  // namespace beamgrasp
