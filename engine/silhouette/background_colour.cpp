#include "engine/silhouette/background_colour.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace beamgrasp {

namespace {

constexpr long kMaxSamples = 20000;
constexpr uint64_t kClusterSeed = 0x5eedc0105ULL;  // k-means and GrabCut draw from OpenCV's RNG: seeded, the result is fixed

double ratio_of(const cv::Vec3f& I, const cv::Vec3f& E, double e2) { return I.dot(E) / e2; }

double distortion_of(const cv::Vec3f& I, const cv::Vec3f& E, double a) { return cv::norm(I - cv::Vec3f(float(a) * E)); }

// Whether `c` explains pixel I.
bool explains(const BackgroundColour& c, const cv::Vec3f& I, const ColourBackgroundSettings& s) {
  if (c.dark) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += std::pow((I[k] - c.mean[k]) / c.sigma[k], 2);
    return d2 <= s.dark_sigmas * s.dark_sigmas;
  }
  const double e2 = c.mean.dot(c.mean);
  const double a = ratio_of(I, c.mean, e2);
  if (a < s.darkest_shading || a > 1.0 + s.brightest_shading + 4.0 * c.ratio_sigma) return false;
  // The distortion scales with the brightness: a shadow's chromaticity holds, its size shrinks.
  const double limit = std::max(s.chroma_sigmas * c.chroma_rms, s.min_chroma_share * std::sqrt(e2));
  return distortion_of(I, c.mean, a) <= limit * std::max(a, s.darkest_shading);
}

// `regions` without its components under max(min_area, 1% of the largest).
cv::Mat without_specks(const cv::Mat& regions, double min_area) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(regions, labels, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int l = 1; l < n; ++l) largest = std::max(largest, stats.at<int>(l, cv::CC_STAT_AREA));
  const double floor = std::max(min_area, 0.01 * largest);
  std::vector<uint8_t> keep(size_t(n), 0);
  for (int l = 1; l < n; ++l) keep[size_t(l)] = stats.at<int>(l, cv::CC_STAT_AREA) >= floor ? 255 : 0;
  cv::Mat out(regions.size(), CV_8U);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    auto* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) o[x] = keep[size_t(l[x])];
  }
  return out;
}

cv::Mat disc(int r) { return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)); }

// GrabCut over the object's neighbourhood, seeded by the classification (and the proofs).
cv::Mat grabcut_refined(const cv::Mat& bgr, const cv::Mat& object, const cv::Mat& explained, const cv::Mat& proven_empty,
                        const ColourBackgroundSettings& s) {
  const int reach = std::max(1, s.grabcut_reach_px);
  cv::Mat near;
  cv::dilate(object, near, disc(reach));
  const cv::Rect roi = cv::boundingRect(near);
  if (roi.empty()) return object;
  cv::Mat deep;
  cv::erode(object(roi), deep, disc(2 * reach), {-1, -1}, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat gc(roi.size(), CV_8U);
  for (int y = 0; y < roi.height; ++y)
    for (int x = 0; x < roi.width; ++x) {
      const int yy = y + roi.y, xx = x + roi.x;
      const bool obj = object.at<uint8_t>(yy, xx) != 0, bg_colour = explained.at<uint8_t>(yy, xx) != 0;
      const bool empty = !proven_empty.empty() && proven_empty.at<uint8_t>(yy, xx) != 0;
      uint8_t v;
      if (!near.at<uint8_t>(yy, xx) || (empty && bg_colour)) v = cv::GC_BGD;
      else if (empty) v = cv::GC_PR_BGD;
      else if (deep.at<uint8_t>(y, x)) v = cv::GC_FGD;
      else v = obj ? cv::GC_PR_FGD : cv::GC_PR_BGD;
      gc.at<uint8_t>(y, x) = v;
    }
  cv::Mat bgd_model, fgd_model;
  cv::theRNG() = cv::RNG(kClusterSeed);
  try {
    cv::grabCut(bgr(roi), gc, cv::Rect(), bgd_model, fgd_model, s.grabcut_iterations, cv::GC_INIT_WITH_MASK);
  } catch (const cv::Exception&) {
    return object;  // too few samples of one side to learn it from: the classification stands
  }
  cv::Mat out = cv::Mat::zeros(object.size(), CV_8U);
  cv::Mat(((gc == cv::GC_FGD) | (gc == cv::GC_PR_FGD))).copyTo(out(roi));
  return out;
}

}  // namespace

cv::Mat border_band(cv::Size size, const ColourBackgroundSettings& s) {
  const int w = s.border_px > 0 ? s.border_px : std::max(4, std::min(size.width, size.height) / 50);
  cv::Mat band(size, CV_8U, cv::Scalar(255));
  if (size.width > 2 * w && size.height > 2 * w) band(cv::Rect(w, w, size.width - 2 * w, size.height - 2 * w)).setTo(0);
  return band;
}

BackgroundModel learn_background(const cv::Mat& bgr, const cv::Mat& where, const ColourBackgroundSettings& s) {
  CV_Assert(bgr.type() == CV_8UC3 && where.type() == CV_8U && where.size() == bgr.size());
  BackgroundModel model;
  const long count = cv::countNonZero(where);
  const int k = std::max(1, s.colours);
  if (count < 8L * k) return model;
  const long step = (count + kMaxSamples - 1) / kMaxSamples;
  cv::Mat samples(int((count + step - 1) / step), 3, CV_32F);
  long seen = 0;
  int row = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    const auto* w = where.ptr<uint8_t>(y);
    const auto* p = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x)
      if (w[x] && seen++ % step == 0 && row < samples.rows) {
        for (int c = 0; c < 3; ++c) samples.at<float>(row, c) = p[x][c];
        ++row;
      }
  }
  samples = samples.rowRange(0, row);
  cv::Mat labels, centres;
  cv::theRNG() = cv::RNG(kClusterSeed);
  cv::kmeans(samples, k, labels, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 20, 0.5), 3,
             cv::KMEANS_PP_CENTERS, centres);
  model.samples = row;
  for (int c = 0; c < k; ++c) {
    std::vector<cv::Vec3f> members;
    for (int i = 0; i < row; ++i)
      if (labels.at<int>(i) == c) members.emplace_back(samples.at<float>(i, 0), samples.at<float>(i, 1), samples.at<float>(i, 2));
    const double share = double(members.size()) / row;
    if (share < s.min_colour_share || members.empty()) continue;
    BackgroundColour colour;
    colour.share = share;
    cv::Vec3d sum(0, 0, 0);
    for (const auto& m : members) sum += cv::Vec3d(m);
    colour.mean = cv::Vec3f(sum / double(members.size()));
    cv::Vec3d var(0, 0, 0);
    for (const auto& m : members)
      for (int ch = 0; ch < 3; ++ch) var[ch] += std::pow(m[ch] - colour.mean[ch], 2);
    for (int ch = 0; ch < 3; ++ch) colour.sigma[ch] = float(std::max(4.0, std::sqrt(var[ch] / members.size())));
    const double e2 = colour.mean.dot(colour.mean);
    colour.dark = std::sqrt(e2) < s.dark_norm;
    if (!colour.dark) {
      double ra = 0, ra2 = 0, cd2 = 0;
      for (const auto& m : members) {
        const double a = ratio_of(m, colour.mean, e2);
        ra += a;
        ra2 += a * a;
        cd2 += std::pow(distortion_of(m, colour.mean, a), 2);
      }
      const double n = double(members.size());
      colour.ratio_sigma = float(std::sqrt(std::max(0.0, ra2 / n - std::pow(ra / n, 2))));
      colour.chroma_rms = float(std::sqrt(cd2 / n));
    }
    model.colours.push_back(colour);
  }
  return model;
}

cv::Mat background_pixels(const cv::Mat& bgr, const BackgroundModel& model, const ColourBackgroundSettings& s) {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat out(bgr.size(), CV_8U);
  cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const auto* p = bgr.ptr<cv::Vec3b>(y);
      auto* o = out.ptr<uint8_t>(y);
      for (int x = 0; x < bgr.cols; ++x) {
        const cv::Vec3f I(p[x]);
        bool bg = false;
        for (const auto& c : model.colours)
          if ((bg = explains(c, I, s))) break;
        o[x] = bg ? 255 : 0;
      }
    }
  });
  return out;
}

bool border_looks_dark(const cv::Mat& grey, double dark_level, double share) {
  CV_Assert(grey.type() == CV_8U);
  const cv::Mat band = border_band(grey.size(), ColourBackgroundSettings{});
  const long all = cv::countNonZero(band);
  if (all == 0) return true;
  const long dark = cv::countNonZero(band & (grey <= dark_level));
  return double(dark) >= share * double(all);
}

ColourSegmentation segment_by_colour(const cv::Mat& image, const ColourBackgroundSettings& s, double min_area,
                                     const cv::Mat& proven_empty) {
  cv::Mat bgr = image;
  if (image.channels() == 1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  CV_Assert(bgr.type() == CV_8UC3);
  ColourSegmentation out;
  cv::Mat where = border_band(bgr.size(), s);
  if (!proven_empty.empty()) {
    // Learnt only well away from the model: a thin part the other views missed lies just beside
    // it, and its colour learnt as background would erase it in this view too.
    const double diagonal = std::hypot(double(bgr.cols), double(bgr.rows));
    const int away = std::max(s.min_sample_distance_px, int(std::lround(s.sample_distance_share * diagonal)));
    cv::Mat far;
    cv::erode(proven_empty, far, disc(away), {-1, -1}, 1, cv::BORDER_CONSTANT, cv::Scalar(255));
    where |= far;
  }
  out.model = learn_background(bgr, where, s);
  out.explained = background_pixels(bgr, out.model, s);
  cv::Mat object = ~out.explained;
  cv::morphologyEx(object, object, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  object = without_specks(object, min_area);
  if (s.grabcut_iterations > 0 && cv::countNonZero(object) > 0)
    object = without_specks(grabcut_refined(bgr, object, out.explained, proven_empty, s), min_area);
  out.object = object;
  return out;
}

}  // namespace beamgrasp
