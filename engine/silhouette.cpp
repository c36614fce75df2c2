#include "engine/silhouette.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "engine/errors.hpp"

namespace beamgrasp {

namespace {

double median_of(const cv::Mat& grey, const cv::Mat& region) {
  int hist[256] = {0};
  int n = 0;
  for (int y = 0; y < grey.rows; ++y) {
    const auto* g = grey.ptr<uint8_t>(y);
    const auto* r = region.ptr<uint8_t>(y);
    for (int x = 0; x < grey.cols; ++x)
      if (r[x]) {
        ++hist[g[x]];
        ++n;
      }
  }
  if (n == 0) return -1;
  int acc = 0;
  for (int i = 0; i < 256; ++i) {
    acc += hist[i];
    if (2 * acc >= n) return i;
  }
  return 255;
}

bool touches_border(const cv::Mat& mask) {
  const int w = mask.cols, h = mask.rows;
  return cv::countNonZero(mask.row(0)) || cv::countNonZero(mask.row(h - 1)) || cv::countNonZero(mask.col(0)) ||
         cv::countNonZero(mask.col(w - 1));
}

}  // namespace

Silhouette extract_silhouette(const cv::Mat& image, const SilhouetteSettings& s, const std::string& view_name) {
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else grey = image;
  // 1. Edges.
  const cv::Mat edges = detect_edges(grey, s.edges);
  // 2. Boundary following with the full nesting.
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(edges, contours, hierarchy, cv::RETR_TREE, cv::CHAIN_APPROX_NONE);
  std::vector<int> depth(contours.size(), 0);
  for (size_t i = 0; i < contours.size(); ++i)
    for (int p = hierarchy[i][3]; p >= 0; p = hierarchy[p][3]) ++depth[i];
  // 3. Fill the outer boundaries of edge regions (even depth) that are large enough.
  Silhouette out;
  out.mask = cv::Mat::zeros(grey.size(), CV_8U);
  std::vector<size_t> order(contours.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return depth[a] < depth[b]; });
  for (size_t i : order)
    if (depth[i] % 2 == 0 && (s.paper_fill ? depth[i] == 0 : true) &&
        std::abs(cv::contourArea(contours[i])) >= s.min_region_area)
      cv::drawContours(out.mask, contours, int(i), cv::Scalar(255), cv::FILLED);
  if (cv::countNonZero(out.mask) == 0)
    throw PipelineError(view_name + ": empty silhouette (the object is not seen in this view)");
  if (!s.paper_fill) {
    // 4. The background's grey: everything outside the filled outer regions.
    cv::Mat outside;
    cv::bitwise_not(out.mask, outside);
    const double bg = median_of(grey, outside);
    // 5. Inner regions (odd depth) that look like the pad are holes: clear them, innermost last.
    for (size_t i : order) {
      if (depth[i] % 2 == 0) {
        if (depth[i] > 0 && std::abs(cv::contourArea(contours[i])) >= s.min_region_area)
          cv::drawContours(out.mask, contours, int(i), cv::Scalar(255), cv::FILLED);
        continue;
      }
      if (std::abs(cv::contourArea(contours[i])) < s.min_region_area) continue;
      // The region's median grey, over its bounding box only.
      const cv::Rect box = cv::boundingRect(contours[i]);
      cv::Mat region = cv::Mat::zeros(box.size(), CV_8U);
      cv::drawContours(region, contours, int(i), cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(), 0,
                       -box.tl());
      const double m = median_of(grey(box), region);
      if (bg >= 0 && m >= 0 && std::abs(m - bg) <= s.background_tolerance) {
        cv::drawContours(out.mask, contours, int(i), cv::Scalar(0), cv::FILLED);
        ++out.holes_kept;
      }
    }
  }
  out.touches_border = touches_border(out.mask);
  return out;
}

Silhouette view_silhouette(const View& v, size_t index, const SilhouetteSettings& s) {
  const std::string name = "views[" + std::to_string(index) + "] (" + v.image_file + ")";
  Silhouette sil;
  if (!v.mask.empty()) {
    sil.mask = v.mask;
    sil.from_capture = true;
    if (cv::countNonZero(sil.mask) == 0) throw PipelineError(name + ": empty mask");
    sil.touches_border = touches_border(sil.mask);
  } else {
    if (v.image.empty()) throw PipelineError(name + ": image not decoded");
    sil = extract_silhouette(v.image, s, name);
  }
  return sil;
}

std::vector<Silhouette> extract_silhouettes(const Capture& capture, const SilhouetteSettings& s) {
  std::vector<Silhouette> out;
  for (size_t i = 0; i < capture.views.size(); ++i) out.push_back(view_silhouette(capture.views[i], i, s));
  return out;
}

}  // namespace beamgrasp
