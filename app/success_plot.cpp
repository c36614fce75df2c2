#include "app/success_plot.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>

#include <opencv2/imgproc.hpp>

#include "io/image_file.hpp"

namespace beamgrasp::app {

namespace {

const cv::Scalar kBlack(0, 0, 0), kGrey(200, 200, 200), kWhite(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// An object's name as a reader knows it: its file's stem ("box" for /data/set/box.obj), at most
// 18 characters so that a legend row fits.
std::string shown_name(const std::string& object) {
  std::string stem = std::filesystem::path(object).stem().string();
  if (stem.empty()) stem = object;
  return stem.size() > 18 ? stem.substr(0, 17) + "~" : stem;
}

std::string percent(double rate) {
  char b[16];
  std::snprintf(b, sizeof b, "%.0f%%", 100.0 * rate);
  return b;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45) {
  cv::putText(img, s, at, kFont, scale, kBlack, 1, cv::LINE_AA);
}

cv::Scalar colour_of(size_t index, bool all) {
  if (all) return cv::Scalar(90, 90, 90);  // dark grey: its whisker (black) stays visible
  return cv::Scalar(double(60 + (index * 97) % 180), double(40 + (index * 53) % 200), double(200 - (index * 71) % 180));
}

struct Rate {
  int held = 0, runs = 0;
  double rate() const { return runs > 0 ? double(held) / runs : 0.0; }
};

// Each object's (and all objects') rate at one level.
Rate rate_of(const std::vector<EvalRecord>& records, const std::string* object, double level) {
  Rate r;
  for (const EvalRecord& e : records)
    if (e.level == level && (!object || e.object == *object)) {
      r.held += e.success;
      ++r.runs;
    }
  return r;
}

// One level: a horizontal bar per object, its interval as a whisker, the rate written beside it.
cv::Mat bars_by_object(const std::vector<EvalRecord>& records, const std::vector<std::string>& objects, double level) {
  const int row = 24, left = 170, right = 110, top = 50, bottom = 40;
  const int rows = int(objects.size()) + 1;
  const int W = 760, H = top + row * rows + bottom;
  cv::Mat img(H, W, CV_8UC3, kWhite);
  const int plot_w = W - left - right;
  auto px = [&](double rate) { return left + int(plot_w * std::clamp(rate, 0.0, 1.0)); };
  for (int p = 0; p <= 100; p += 20) {
    cv::line(img, {px(p / 100.0), top - 5}, {px(p / 100.0), H - bottom}, kGrey, 1);
    text(img, std::to_string(p) + "%", {px(p / 100.0) - 12, H - bottom + 18});
  }
  char title[96];
  std::snprintf(title, sizeof title, "pick success rate, error level %g (Wilson 95%%)", level);
  text(img, title, {10, 25}, 0.55);
  for (int i = 0; i < rows; ++i) {
    const bool all = i == rows - 1;
    const std::string* object = all ? nullptr : &objects[size_t(i)];
    const Rate r = rate_of(records, object, level);
    const int y = top + row * i;
    const cv::Scalar colour = colour_of(size_t(i), all);
    text(img, all ? "all" : shown_name(*object), {10, y + 16});
    cv::rectangle(img, {left, y + 4}, {px(r.rate()), y + row - 4}, colour, cv::FILLED);
    const auto [lo, hi] = wilson_interval(r.held, r.runs);
    cv::line(img, {px(lo), y + row / 2}, {px(hi), y + row / 2}, kBlack, 1, cv::LINE_AA);
    cv::line(img, {px(lo), y + 6}, {px(lo), y + row - 6}, kBlack, 1);
    cv::line(img, {px(hi), y + 6}, {px(hi), y + row - 6}, kBlack, 1);
    text(img, std::to_string(r.held) + "/" + std::to_string(r.runs) + " " + percent(r.rate()), {W - right + 8, y + 16});
  }
  return img;
}

// Several levels: a line per object against the level, the interval as a bar at each level, the
// legend beside it (the picture as tall as the legend needs).
cv::Mat lines_by_level(const std::vector<EvalRecord>& records, const std::vector<std::string>& objects,
                       const std::set<double>& levels) {
  const int left = 70, right = 190, top = 40, bottom = 60, legend_row = 18;
  const int rows = int(objects.size()) + 1;
  const int W = 760, H = std::max(480, top + legend_row * rows + bottom);
  cv::Mat img(H, W, CV_8UC3, kWhite);
  const double lmax = std::max(1.0, *levels.rbegin());
  auto px = [&](double level) { return int(left + 20 + (W - left - right - 50) * level / lmax); };
  // The rate axis spans 50-100%: below that the run is broken, and the differences that matter
  // are at the top.
  auto py = [&](double rate) { return int(top + (H - top - bottom) * (1.0 - std::clamp((rate - 0.5) / 0.5, 0.0, 1.0))); };
  for (int p = 50; p <= 100; p += 10) {
    cv::line(img, {left, py(p / 100.0)}, {W - right, py(p / 100.0)}, kGrey, 1);
    text(img, std::to_string(p) + "%", {8, py(p / 100.0) + 5});
  }
  for (double l : levels) {
    cv::line(img, {px(l), top}, {px(l), H - bottom}, kGrey, 1);
    char name[32];
    std::snprintf(name, sizeof name, "%g", l);
    text(img, name, {px(l) - 5, H - bottom + 20}, 0.5);
  }
  text(img, "error level (1: a real arm's errors)", {left + 120, H - 15}, 0.5);
  text(img, "pick success rate (Wilson 95%)", {left, 25}, 0.55);
  for (int i = 0; i < rows; ++i) {
    const bool all = i == rows - 1;
    const std::string* object = all ? nullptr : &objects[size_t(i)];
    const cv::Scalar colour = colour_of(size_t(i), all);
    // Each object's marks a little apart, so that equal rates stay readable.
    const int offset = int(2.0 * (double(i) - rows / 2.0));
    cv::Point prev(-1, -1);
    for (double l : levels) {
      const Rate r = rate_of(records, object, l);
      if (r.runs == 0) continue;
      const cv::Point p(px(l) + offset, py(r.rate()));
      const auto [lo, hi] = wilson_interval(r.held, r.runs);
      cv::line(img, {p.x, py(lo)}, {p.x, py(hi)}, colour, 1);
      cv::circle(img, p, all ? 5 : 3, colour, cv::FILLED, cv::LINE_AA);
      if (prev.x >= 0) cv::line(img, prev, p, colour, all ? 3 : 1, cv::LINE_AA);
      prev = p;
    }
    const int y = top + legend_row * i;
    cv::line(img, {W - right + 15, y + 8}, {W - right + 35, y + 8}, colour, all ? 3 : 2);
    text(img, all ? "all" : shown_name(*object), {W - right + 40, y + 13});
  }
  return img;
}

}  // namespace

void write_success_plot(const std::vector<EvalRecord>& records, const std::filesystem::path& png) {
  std::set<double> levels;
  std::vector<std::string> objects;
  for (const EvalRecord& r : records) {
    levels.insert(r.level);
    if (std::find(objects.begin(), objects.end(), r.object) == objects.end()) objects.push_back(r.object);
  }
  if (levels.empty()) levels.insert(1.0);
  const cv::Mat img = levels.size() == 1 ? bars_by_object(records, objects, *levels.begin())
                                         : lines_by_level(records, objects, levels);
  io::write_png_file(png, img);
}

}  // namespace beamgrasp::app
