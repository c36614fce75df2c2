#include "engine/silhouette/silhouette.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "engine/core/parallel_each.hpp"
#include "engine/silhouette/silhouette_boundary.hpp"

namespace beamgrasp {

namespace {

// A histogram of grey levels: what every median here is read from.
struct GreyHistogram {
  long count[256] = {0};
  long n = 0;
  // The least level at or below which half the pixels lie; -1 when empty.
  double median() const {
    if (n == 0) return -1;
    long acc = 0;
    for (int i = 0; i < 256; ++i) {
      acc += count[i];
      if (2 * acc >= n) return i;
    }
    return 255;
  }
  void add(const cv::Mat& grey, const cv::Mat& region, long sign) {
    for (int y = 0; y < grey.rows; ++y) {
      const auto* g = grey.ptr<uint8_t>(y);
      const auto* r = region.ptr<uint8_t>(y);
      for (int x = 0; x < grey.cols; ++x)
        if (r[x]) count[g[x]] += sign;
    }
    n += sign * long(cv::countNonZero(region));
  }
};

// The histogram of the whole image (OpenCV's, which counts in several sub-histograms at once; it
// counts in floats, exact under 2^24 pixels, so a larger image is counted here).
GreyHistogram image_histogram(const cv::Mat& grey) {
  if (grey.total() >= (size_t(1) << 24)) {
    GreyHistogram out;
    out.add(grey, cv::Mat(grey.size(), CV_8U, cv::Scalar(255)), 1);
    return out;
  }
  cv::Mat h;
  const int channels[] = {0}, size[] = {256};
  const float range[] = {0, 256};
  const float* ranges[] = {range};
  cv::calcHist(&grey, 1, channels, cv::Mat(), h, 1, size, ranges);
  GreyHistogram out;
  for (int i = 0; i < 256; ++i) out.count[i] = long(h.at<float>(i));
  out.n = long(grey.total());
  return out;
}

// The histogram of the pixels outside `region`: the whole image's, less the region's (counted over
// its bounding box only). The same counts as a pass over every pixel outside it.
GreyHistogram histogram_outside(const GreyHistogram& whole, const cv::Mat& grey, const cv::Mat& region) {
  GreyHistogram out = whole;
  const cv::Rect box = cv::boundingRect(region);
  if (!box.empty()) out.add(grey(box), region(box), -1);
  return out;
}

double median_of(const cv::Mat& grey, const cv::Mat& region) {
  GreyHistogram h;
  h.add(grey, region, 1);
  return h.median();
}

bool touches_border(const cv::Mat& mask) {
  const int w = mask.cols, h = mask.rows;
  return cv::countNonZero(mask.row(0)) || cv::countNonZero(mask.row(h - 1)) || cv::countNonZero(mask.col(0)) ||
         cv::countNonZero(mask.col(w - 1));
}

// Where the object runs out of the frame its edge band stops at the border and encloses nothing,
// so the fill would leave it out: the border pixels clearly brighter than the pad (the border's
// median, as most of the border is pad) become edge pixels, which closes the band along the border.
void close_along_the_border(const cv::Mat& grey, const SilhouetteSettings& s, cv::Mat& edges) {
  const int w = grey.cols, h = grey.rows;
  std::vector<cv::Point> border;
  for (int x = 0; x < w; ++x) border.insert(border.end(), {{x, 0}, {x, h - 1}});
  for (int y = 1; y + 1 < h; ++y) border.insert(border.end(), {{0, y}, {w - 1, y}});
  int hist[256] = {0};
  for (const auto& p : border) ++hist[grey.at<uint8_t>(p)];
  int median = 0;
  for (int acc = 0; median < 256; ++median)
    if (2 * (acc += hist[median]) >= int(border.size())) break;
  const double level = median + 2.0 * s.min_contrast;
  for (const auto& p : border)
    if (grey.at<uint8_t>(p) > level) edges.at<uint8_t>(p) = 255;
}

// The mask of the labels `keep` marks (255 or 0 per label).
cv::Mat mask_of_labels(const cv::Mat& labels, const std::vector<uint8_t>& keep) {
  cv::Mat out(labels.size(), CV_8U);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    auto* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) o[x] = keep[size_t(l[x])];
  }
  return out;
}

// The edge method (steps 1-3 of II.D, plus the pad-like inner regions cleared when not paper_fill):
// a region at or outside the true boundary.
cv::Mat edge_fill(const cv::Mat& grey, const GreyHistogram& whole, const SilhouetteSettings& s, int& holes) {
  cv::Mat edges = detect_edges(grey, s.edges);
  if (!s.paper_fill) close_along_the_border(grey, s, edges);
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(edges, contours, hierarchy, cv::RETR_TREE, cv::CHAIN_APPROX_NONE);
  std::vector<int> depth(contours.size(), 0);
  for (size_t i = 0; i < contours.size(); ++i)
    for (int p = hierarchy[i][3]; p >= 0; p = hierarchy[p][3]) ++depth[i];
  // Fill the outer boundaries of edge regions (even depth) that are large enough.
  cv::Mat mask = cv::Mat::zeros(grey.size(), CV_8U);
  std::vector<size_t> order(contours.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return depth[a] < depth[b]; });
  for (size_t i : order)
    if (depth[i] % 2 == 0 && (s.paper_fill ? depth[i] == 0 : true) &&
        std::abs(cv::contourArea(contours[i])) >= s.min_region_area)
      cv::drawContours(mask, contours, int(i), cv::Scalar(255), cv::FILLED);
  holes = 0;
  if (s.paper_fill || cv::countNonZero(mask) == 0) return mask;
  // The pad's grey: everything outside the filled outer regions.
  const double bg = histogram_outside(whole, grey, mask).median();
  // Inner regions (odd depth) that look like the pad: clear them, innermost last.
  for (size_t i : order) {
    if (depth[i] % 2 == 0) {
      if (depth[i] > 0 && std::abs(cv::contourArea(contours[i])) >= s.min_region_area)
        cv::drawContours(mask, contours, int(i), cv::Scalar(255), cv::FILLED);
      continue;
    }
    if (std::abs(cv::contourArea(contours[i])) < s.min_region_area) continue;
    // The region's median grey, over its bounding box only.
    const cv::Rect box = cv::boundingRect(contours[i]);
    cv::Mat region = cv::Mat::zeros(box.size(), CV_8U);
    cv::drawContours(region, contours, int(i), cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(), 0, -box.tl());
    const double m = median_of(grey(box), region);
    if (bg >= 0 && m >= 0 && std::abs(m - bg) <= s.background_tolerance) {
      cv::drawContours(mask, contours, int(i), cv::Scalar(0), cv::FILLED);
      ++holes;
    }
  }
  return mask;
}

// The region-based half of the coarse silhouette: connected regions clearly brighter than the pad
// (its median grey plus min_contrast) that hold a pixel far brighter still. The edge band alone
// leaks wherever a stretch of the outline has too little contrast to make an edge (a shadowed
// flank against a black background, or the object running out of the frame): its fill then
// loses the whole inside. The bright region cannot leak that way.
cv::Mat bright_region(const cv::Mat& grey, const GreyHistogram& whole, const cv::Mat& edge_region,
                      const SilhouetteSettings& s) {
  const double pad = std::max(0.0, histogram_outside(whole, grey, edge_region).median());
  cv::Mat low;
  cv::threshold(grey, low, pad + s.min_contrast, 255, cv::THRESH_BINARY);
  // Labelled over the box of what passed only (every region lies in it, and labelling the whole
  // image cost more than the rest of this step); nothing outside it is bright.
  cv::Mat out = cv::Mat::zeros(grey.size(), CV_8U);
  const cv::Rect box = cv::boundingRect(low);
  if (box.empty()) return out;
  const cv::Mat g_box = grey(box);
  cv::Mat labels;
  const int n = cv::connectedComponents(low(box), labels, 8, CV_32S);
  std::vector<uint8_t> strong(size_t(n), 0);
  std::vector<int> area(size_t(n), 0);
  const double strong_level = pad + 3.0 * s.min_contrast;
  for (int y = 0; y < g_box.rows; ++y) {
    const auto* g = g_box.ptr<uint8_t>(y);
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < g_box.cols; ++x) {
      ++area[size_t(l[x])];
      if (l[x] > 0 && g[x] > strong_level) strong[size_t(l[x])] = 255;
    }
  }
  for (int l = 1; l < n; ++l)
    if (area[size_t(l)] < s.min_region_area) strong[size_t(l)] = 0;
  strong[0] = 0;
  mask_of_labels(labels, strong).copyTo(out(box));
  return out;
}

// `mask` with every region enclosed by it filled (its outer contours, filled).
cv::Mat fill_enclosed(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> outer;
  cv::findContours(mask.clone(), outer, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::Mat solid = cv::Mat::zeros(mask.size(), CV_8U);
  cv::drawContours(solid, outer, -1, cv::Scalar(255), cv::FILLED);
  return solid;
}

// `regions` without its connected components smaller than min_area.
cv::Mat without_small_components(const cv::Mat& regions, double min_area, int& kept) {
  // Labels, then each one's area counted here: connectedComponentsWithStats gives the same areas,
  // but its statistics took five times the labelling.
  cv::Mat labels;
  const int n = cv::connectedComponents(regions, labels, 8, CV_32S);
  std::vector<int> area(size_t(n), 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) ++area[size_t(l[x])];
  }
  std::vector<uint8_t> keep(size_t(n), 0);
  kept = 0;
  for (int l = 1; l < n; ++l)
    if (area[size_t(l)] >= min_area) {
      keep[size_t(l)] = 255;
      ++kept;
    }
  return mask_of_labels(labels, keep);
}

// The object's grey beside boundary pixel (x, y) of region `set` (`inner`: its pixels whose
// 4-neighbours are all set): the median of its 8 neighbours inside (the surface the boundary pixel
// mixes with the pad: a dark rim's own level, not the bright face beyond it, nor a highlight; a
// median, so that noise does not bias it), or, on a part too thin to have an inside, its brightest
// set neighbour (itself included).
double object_level_beside(const cv::Mat& g, const cv::Mat& set, const cv::Mat& inner, int y, int x) {
  int inside[8], n_inside = 0, brightest = g.at<uint8_t>(y, x);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int yy = y + dy, xx = x + dx;
      if ((dy == 0 && dx == 0) || yy < 0 || xx < 0 || yy >= g.rows || xx >= g.cols || !set.at<uint8_t>(yy, xx)) continue;
      const int v = g.at<uint8_t>(yy, xx);
      if (inner.at<uint8_t>(yy, xx) && n_inside < 8) inside[n_inside++] = v;
      brightest = std::max(brightest, v);
    }
  if (n_inside == 0) return brightest;
  for (int i = 1; i < n_inside; ++i)  // insertion sort: at most 8 (std::sort here trips GCC 12's -Warray-bounds)
    for (int j = i; j > 0 && inside[j - 1] > inside[j]; --j) std::swap(inside[j - 1], inside[j]);
  return n_inside % 2 ? inside[n_inside / 2] : 0.5 * (inside[n_inside / 2 - 1] + inside[n_inside / 2]);
}

// The object's share of each pixel on either side of the refined boundary `o` (within the band
// `b`, or beside it): a = (grey - pad) / (object - pad), clamped to [0, 1], with the pad level the
// local one and the object level that of the surface beside the boundary (the median of an outer
// pixel's inner neighbours, as the mid-level rule takes it; a pad-side pixel takes the mean of its
// object neighbours'). On a box-filtered edge that is the pixel's coverage. Left at -1 where the
// contrast is under the floor (no estimate).
template <class PadLevel>
void estimate_coverage(const cv::Mat& g, const cv::Mat& o, const cv::Mat& b, PadLevel pad_level_at, double half_floor,
                       cv::Mat cov) {
  cv::Mat inner;
  cv::erode(o, inner, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)), {-1, -1}, 1, cv::BORDER_REPLICATE);
  cv::Mat object_level(o.size(), CV_32F, cv::Scalar(-1.0f));
  auto set_at = [&](int y, int x) { return y >= 0 && x >= 0 && y < o.rows && x < o.cols && o.at<uint8_t>(y, x); };
  auto near_band = [&](int y, int x) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int yy = y + dy, xx = x + dx;
        if (yy >= 0 && xx >= 0 && yy < o.rows && xx < o.cols && b.at<uint8_t>(yy, xx)) return true;
      }
    return false;
  };
  // The outer layer's object levels.
  for (int y = 0; y < o.rows; ++y)
    for (int x = 0; x < o.cols; ++x) {
      if (!o.at<uint8_t>(y, x) || inner.at<uint8_t>(y, x) || !near_band(y, x)) continue;
      object_level.at<float>(y, x) = float(object_level_beside(g, o, inner, y, x));
    }
  const int dx4[4] = {1, -1, 0, 0}, dy4[4] = {0, 0, 1, -1};
  for (int y = 0; y < o.rows; ++y)
    for (int x = 0; x < o.cols; ++x) {
      double level = object_level.at<float>(y, x);
      if (level < 0 && !o.at<uint8_t>(y, x)) {
        // A pad-side pixel: the mean level of its outer-layer 4-neighbours.
        double sum = 0;
        int n = 0;
        for (int k = 0; k < 4; ++k) {
          const int yy = y + dy4[k], xx = x + dx4[k];
          if (set_at(yy, xx) && object_level.at<float>(yy, xx) >= 0) sum += object_level.at<float>(yy, xx), ++n;
        }
        if (n) level = sum / n;
      }
      if (level < 0) continue;
      const double pad = pad_level_at(y, x);
      if (!(level - pad >= 2.0 * half_floor)) continue;
      cov.at<float>(y, x) = float(std::clamp((g.at<uint8_t>(y, x) - pad) / (level - pad), 0.0, 1.0));
    }
}

// `coverage` made whole and consistent with `mask`: every pixel's share, 1 inside and 0 outside
// where there is no estimate, and each held to its side of one half (outside under it, so that
// "share >= 1/2" is exactly the mask).
cv::Mat complete_coverage(const cv::Mat& mask, const cv::Mat& coverage) {
  cv::Mat out(mask.size(), CV_32F);
  for (int y = 0; y < mask.rows; ++y) {
    const uint8_t* m = mask.ptr<uint8_t>(y);
    const float* c = coverage.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < mask.cols; ++x)
      o[x] = share_on_its_side(c[x], m[x] != 0, 0.4999f);
  }
  return out;
}

}  // namespace

cv::Mat refine_boundary(const cv::Mat& grey, const cv::Mat& coarse, const SilhouetteSettings& s, cv::Mat* coverage) {
  CV_Assert(grey.type() == CV_8U && coarse.type() == CV_8U && grey.size() == coarse.size());
  cv::Mat out = coarse.clone();
  if (coverage) {
    coverage->create(grey.size(), CV_32F);
    coverage->setTo(-1.0f);
  }
  if (cv::countNonZero(coarse) == 0) return out;
  // The pixels to decide: inside the coarse region, within band_px of its boundary (holes included).
  const int band = std::max(1, s.band_px);
  // Eroded over the region's box widened by the disc (the filter reads the pixels beyond a
  // submatrix from the image itself, and outside the box there is nothing to erode): the whole
  // image's answer, for the box's pixels.
  const cv::Rect coarse_box = (cv::boundingRect(coarse) + cv::Size(2 * band + 2, 2 * band + 2) -
                               cv::Point(band + 1, band + 1)) &
                              cv::Rect(0, 0, grey.cols, grey.rows);
  cv::Mat in_band = cv::Mat::zeros(grey.size(), CV_8U), deep;
  cv::erode(coarse(coarse_box), deep, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * band + 1, 2 * band + 1)),
            {-1, -1}, 1, cv::BORDER_REPLICATE);
  cv::Mat(coarse(coarse_box) & ~deep).copyTo(in_band(coarse_box));
  const cv::Rect band_box = cv::boundingRect(in_band);
  if (band_box.empty()) return out;
  // Work within the band's box, widened by the pad window.
  const int margin = s.pad_window / 2 + 2;
  const cv::Rect roi = (band_box + cv::Size(2 * margin, 2 * margin) - cv::Point(margin, margin)) &
                       cv::Rect(0, 0, grey.cols, grey.rows);
  const cv::Mat g = grey(roi), c = coarse(roi), b = in_band(roi);
  // B: the local pad level, the mean of the pad pixels (outside the coarse region) in the window.
  // The window sums are integers (at most 441 x 255 < 2^24), so summed in integers they are the
  // float sums exactly, for a fraction of the time.
  cv::Mat pad_u8, pad_grey, pad_one, pad_sum, pad_count;
  cv::bitwise_not(c, pad_u8);
  cv::bitwise_and(g, pad_u8, pad_grey);
  cv::bitwise_and(pad_u8, cv::Scalar(1), pad_one);
  const cv::Size win(s.pad_window, s.pad_window);
  cv::boxFilter(pad_grey, pad_sum, CV_32S, win, {-1, -1}, false, cv::BORDER_REPLICATE);
  cv::boxFilter(pad_one, pad_count, CV_32S, win, {-1, -1}, false, cv::BORDER_REPLICATE);
  pad_sum.convertTo(pad_sum, CV_32F);
  pad_count.convertTo(pad_count, CV_32F);
  const double pad_median = std::max(0.0, median_of(g, pad_u8));
  // The pad's noise (mean absolute deviation from its local level, as a Gaussian sigma) sets the
  // contrast floor: a pad pixel must not pass as object by noise alone.
  double dev = 0;
  long n_dev = 0;
  for (int y = 0; y < g.rows; ++y) {
    const uint8_t* gv = g.ptr<uint8_t>(y);
    const float* ps = pad_sum.ptr<float>(y);
    const float* pc = pad_count.ptr<float>(y);
    const uint8_t* pm = pad_u8.ptr<uint8_t>(y);
    for (int x = 0; x < g.cols; ++x)
      if (pm[x] && pc[x] > 0.5f) {
        dev += std::abs(float(gv[x]) - ps[x] / pc[x]);
        ++n_dev;
      }
  }
  const double sigma = n_dev ? 1.2533 * dev / double(n_dev) : 0.0;
  const double half_floor = 0.5 * std::max(s.min_contrast, 8.0 * sigma);
  // 1. Clearly brighter than the pad: every pixel of the band above the contrast floor.
  auto pad_level_at = [&](int y, int x) {
    const float count = pad_count.at<float>(y, x);
    return count > 0.5f ? double(pad_sum.at<float>(y, x)) / count : pad_median;
  };
  cv::Mat o = out(roi);
  for (int y = 0; y < g.rows; ++y) {
    const uint8_t* gv = g.ptr<uint8_t>(y);
    const uint8_t* bv = b.ptr<uint8_t>(y);
    uint8_t* ov = o.ptr<uint8_t>(y);
    for (int x = 0; x < g.cols; ++x)
      if (bv[x]) ov[x] = gv[x] > pad_level_at(y, x) + half_floor ? 255 : 0;
  }
  // 2. Its outer layer (a 4-neighbour is not object) holds the pixels the boundary crosses. Each
  // keeps its place when it is at least half way from the pad to the object beside it
  // (object_level_beside).
  cv::Mat low = o.clone(), inner;
  cv::erode(low, inner, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)), {-1, -1}, 1, cv::BORDER_REPLICATE);
  // The band's outer-layer pixels, found at once (each reads `low`, never `o`: any order is this one).
  std::vector<cv::Point> outer_layer;
  cv::findNonZero(b & low & ~inner, outer_layer);
  for (const cv::Point& at : outer_layer) {
    const int y = at.y, x = at.x;
    const double object_level = object_level_beside(g, low, inner, y, x);
    const double pad_level = pad_level_at(y, x);
    if (g.at<uint8_t>(y, x) - pad_level < 0.5 * (object_level - pad_level)) o.at<uint8_t>(y, x) = 0;
  }
  if (coverage) estimate_coverage(g, o, b, pad_level_at, half_floor, (*coverage)(roi));
  return out;
}

namespace {

// The view segmented against learnt background colours: the object GrabCut settles, its dark
// creases closed and its enclosed regions filled as on the pad path (those regions are the
// candidate holes), grown by the margin.
Silhouette colour_silhouette(const cv::Mat& image, const SilhouetteSettings& s, const std::string& view_name,
                             const cv::Mat& proven_empty) {
  Silhouette out;
  out.by_colour = true;
  ColourSegmentation seg = segment_by_colour(image, s.colour, s.min_region_area, proven_empty);
  out.background = std::move(seg.model);
  if (cv::countNonZero(seg.object) == 0)
    throw PipelineError(view_name + ": empty silhouette (every pixel is one of the background's colours)");
  cv::Mat refined = seg.object;
  if (s.close_px > 0)
    cv::morphologyEx(refined, refined, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * s.close_px + 1, 2 * s.close_px + 1)),
                     {-1, -1}, 1, cv::BORDER_REPLICATE);
  cv::Mat mask = fill_enclosed(refined);
  const cv::Mat candidates = without_small_components(mask & ~refined, s.min_region_area, out.hole_candidate_count);
  if (out.hole_candidate_count > 0) out.hole_candidates = candidates;
  if (s.margin_px > 0)
    cv::dilate(mask, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * s.margin_px + 1, 2 * s.margin_px + 1)));
  out.mask = mask;
  out.touches_border = touches_border(out.mask);
  return out;
}

// The paper's path on the black pad, with the mid-level boundary and the candidate holes.
Silhouette pad_silhouette(const cv::Mat& grey, const SilhouetteSettings& s, const std::string& view_name) {
  Silhouette out;
  int pad_like = 0;
  const GreyHistogram whole = s.paper_fill ? GreyHistogram{} : image_histogram(grey);
  cv::Mat coarse = edge_fill(grey, whole, s, pad_like);
  if (!s.paper_fill) coarse |= bright_region(grey, whole, coarse, s);
  if (cv::countNonZero(coarse) == 0)
    throw PipelineError(view_name + ": empty silhouette (the object is not seen in this view)");
  if (s.paper_fill) {
    out.mask = coarse;
  } else {
    // The boundary at the mid-level, holes' included; then dark creases and shadow lines that
    // reach the outline closed (a morphological closing of `close_px`). A channel a few pixels
    // wide in one view's silhouette carves a slab through every beam it crosses, and the real
    // photographs' creases (the dino's) would eat the model from fifteen sides; a true gap that
    // narrow is lost, which errs towards keeping material.
    cv::Mat refined_full = refine_boundary(grey, coarse, s, s.coverage ? &out.coverage : nullptr);
    // What follows works on the refined region's box, widened by what the closing and the margin
    // can reach and a pixel more: everything beyond it stays empty, so the results are those of
    // the whole image, for a fraction of the pixels.
    const int reach = std::max(0, s.close_px) + std::max(0, s.margin_px) + 2;
    const cv::Rect box = (cv::boundingRect(refined_full) + cv::Size(2 * reach, 2 * reach) - cv::Point(reach, reach)) &
                         cv::Rect(0, 0, grey.cols, grey.rows);
    int kept = 0;
    cv::Mat refined = without_small_components(refined_full(box), s.min_region_area, kept);
    if (kept == 0) throw PipelineError(view_name + ": empty silhouette (the object is not seen in this view)");
    if (s.close_px > 0) {
      const cv::Mat disc =
          cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * s.close_px + 1, 2 * s.close_px + 1));
      cv::morphologyEx(refined, refined, cv::MORPH_CLOSE, disc, {-1, -1}, 1, cv::BORDER_REPLICATE);
    }
    cv::Mat mask = fill_enclosed(refined);
    if (s.margin_px > 0) {
      // The margin grows the mask, and the shares with it: a max filter over the same disc moves a
      // straight edge's share profile out by the margin, and thresholding commutes with it, so
      // "share >= 1/2" stays the grown mask exactly.
      const cv::Mat disc =
          cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * s.margin_px + 1, 2 * s.margin_px + 1));
      if (!out.coverage.empty()) {
        cv::Mat shares = complete_coverage(mask, out.coverage(box));
        cv::dilate(shares, out.coverage(box), disc);
      }
      cv::dilate(mask, mask, disc);
    }
    out.mask = cv::Mat::zeros(grey.size(), CV_8U);
    mask.copyTo(out.mask(box));
    if (pad_like > 0) {
      // Candidates: the enclosed regions the edge method found pad-like (refined boundaries). The
      // coarse region is filled over its own box (it may reach beyond `box`).
      cv::Mat enclosed = mask & ~refined, labels;
      const cv::Rect coarse_box = cv::boundingRect(coarse);
      cv::Mat pad_like_regions = cv::Mat::zeros(grey.size(), CV_8U);
      cv::Mat(fill_enclosed(coarse(coarse_box)) & ~coarse(coarse_box)).copyTo(pad_like_regions(coarse_box));
      const cv::Mat pad_like_here = pad_like_regions(box);
      const int n = cv::connectedComponents(enclosed, labels, 8, CV_32S);
      std::vector<uint8_t> keep(size_t(n), 0);
      for (int y = 0; y < labels.rows; ++y)
        for (int x = 0; x < labels.cols; ++x)
          if (pad_like_here.at<uint8_t>(y, x)) keep[size_t(labels.at<int>(y, x))] = 255;
      keep[0] = 0;
      const cv::Mat candidates =
          without_small_components(mask_of_labels(labels, keep), s.min_region_area, out.hole_candidate_count);
      if (out.hole_candidate_count > 0) {
        out.hole_candidates = cv::Mat::zeros(grey.size(), CV_8U);
        candidates.copyTo(out.hole_candidates(box));
      }
    }
  }
  out.touches_border = touches_border(out.mask);
  return out;
}

}  // namespace

Silhouette extract_silhouette(const cv::Mat& image, const SilhouetteSettings& s, const std::string& view_name,
                              const cv::Mat& proven_empty) {
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else grey = image;
  // The paper's fill is the paper's pad: it never learns colours.
  if (s.paper_fill || s.background == Background::DarkPad) return pad_silhouette(grey, s, view_name);
  if (s.background == Background::Colour || !proven_empty.empty() ||
      (image.channels() == 3 && !border_looks_dark(grey, s.dark_border_level)))
    return colour_silhouette(image, s, view_name, proven_empty);
  // The pad path's own check: on a pad the object leaves most of the image to it.
  try {
    Silhouette pad = pad_silhouette(grey, s, view_name);
    if (double(cv::countNonZero(pad.mask)) <= s.max_pad_share * double(grey.total())) return pad;
  } catch (const PipelineError&) {
    // nothing found on a pad that looked dark: the colours may still find it
  }
  return colour_silhouette(image, s, view_name, proven_empty);
}

Silhouette extract_silhouette(const View& v, size_t index, const SilhouetteSettings& s, const cv::Mat& proven_empty) {
  const std::string name = "views[" + std::to_string(index) + "] (" + v.image_file + ")";
  Silhouette sil;
  if (!v.mask.empty()) {
    sil.mask = v.mask;
    sil.from_capture = true;
    if (cv::countNonZero(sil.mask) == 0) throw PipelineError(name + ": empty mask");
    sil.touches_border = touches_border(sil.mask);
  } else {
    if (v.image.empty()) throw PipelineError(name + ": image not decoded");
    sil = extract_silhouette(v.image, s, name, proven_empty);
  }
  return sil;
}

std::vector<Silhouette> extract_silhouettes(const Capture& capture, const SilhouetteSettings& s) {
  std::vector<Silhouette> out(capture.views.size());
  for_each_index_in_parallel(out.size(), [&](size_t i) { out[i] = extract_silhouette(capture.views[i], i, s); });
  return out;
}

double boundary_offset_px(const cv::Mat& mask, const cv::Mat& truth) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(truth.clone(), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  double length = 0;
  for (const auto& c : contours) length += cv::arcLength(c, true);
  if (length <= 0) return 0.0;
  return double(cv::countNonZero(mask) - cv::countNonZero(truth)) / length;
}

}  // namespace beamgrasp
