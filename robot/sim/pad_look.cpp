#include "robot/sim/pad_look.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

namespace beamgrasp::sim {

cv::Mat dress_pad(const cv::Mat& grey, const cv::Mat& object_mask, const PadLook& look, unsigned seed) {
  CV_Assert(grey.type() == CV_8U && object_mask.type() == CV_8U && grey.size() == object_mask.size());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // The folds: lines at seeded angles and offsets; across each, a valley and a crest beside it.
  struct Fold {
    double nx, ny, offset;
  };
  std::vector<Fold> folds;
  for (int i = 0; i < look.folds; ++i) {
    const double a = 2 * M_PI * unit(rng);
    folds.push_back({std::cos(a), std::sin(a), unit(rng) * std::hypot(grey.cols, grey.rows) * (unit(rng) < 0.5 ? 0.5 : 0.3)});
  }
  // The shadow: the distance from the object, cast away from the light.
  cv::Mat shifted = cv::Mat::zeros(object_mask.size(), CV_8U), distance;
  const cv::Matx23d shift(1, 0, look.shadow_offset_px.x, 0, 1, look.shadow_offset_px.y);
  cv::warpAffine(object_mask, shifted, shift, object_mask.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
  cv::distanceTransform(~(shifted | object_mask), distance, cv::DIST_L2, 5);
  std::normal_distribution<double> noise(0.0, look.noise_sigma);
  const cv::Point2d mid(0.5 * grey.cols, 0.5 * grey.rows);
  cv::Mat out(grey.size(), CV_8UC3);
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x) {
      const uint8_t g = grey.at<uint8_t>(y, x);
      auto& o = out.at<cv::Vec3b>(y, x);
      if (object_mask.at<uint8_t>(y, x)) {
        o = cv::Vec3b(g, g, g);
        continue;
      }
      double shade = 1.0;
      for (const Fold& f : folds) {
        const double d = (x - mid.x) * f.nx + (y - mid.y) * f.ny - f.offset;
        const double w = look.fold_width_px;
        shade *= 1.0 - look.fold_depth * std::exp(-d * d / (w * w)) + 0.5 * look.fold_depth * std::exp(-std::pow(d - 1.5 * w, 2) / (w * w));
      }
      shade *= 1.0 - look.shadow * std::exp(-distance.at<float>(y, x) / look.shadow_px);
      const double spill = std::max(0.0, g - look.pad_level);  // the object's light in a rim pixel
      for (int c = 0; c < 3; ++c)
        o[c] = cv::saturate_cast<uint8_t>(look.light * look.colour[c] * shade + spill + noise(rng));
    }
  return out;
}

}  // namespace beamgrasp::sim
