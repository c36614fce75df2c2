#include "engine/laser/laser.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/calib3d.hpp>

#include "base/error.hpp"
#include "kernels/dispatch.hpp"

namespace beamgrasp {

namespace {

int dominance(const cv::Mat& bgr, int y, int x) { return kernels::red_dominance(bgr.ptr<unsigned char>(y) + 3 * x); }

// The run of column x lit at row y: widened to where the profile falls to a quarter of the
// threshold (so the centroid sees the profile's tails symmetrically), and its dominance-weighted
// centroid appended when the run is not overlong. Returns the row after the run.
int take_run(const cv::Mat& bgr, int x, int y, const LaserExtractSettings& s, std::vector<StripePeak>& peaks) {
  const int quarter = s.red_threshold / 4;
  int y0 = y;
  while (y0 > 0 && dominance(bgr, y0 - 1, x) >= quarter) --y0;
  int y1 = y;
  while (y1 + 1 < bgr.rows && dominance(bgr, y1 + 1, x) >= quarter) ++y1;
  double sw = 0, swy = 0, peak = 0;
  for (int k = y0; k <= y1; ++k) {
    const double w = std::max<int>(0, dominance(bgr, k, x));
    sw += w;
    swy += w * k;
    peak = std::max(peak, w);
  }
  if (y1 - y0 + 1 <= s.max_run && sw > 0) peaks.push_back({double(x), swy / sw, peak, y0, y1});
  return y1 + 1;
}

bool is_bgr8(const cv::Mat& m) { return !m.empty() && m.type() == CV_8UC3; }

}  // namespace

std::vector<StripePeak> find_stripe_peaks(const cv::Mat& bgr, const LaserExtractSettings& s) {
  return find_stripe_peaks_with(kernels::active_kernels().first_lit_pixel, bgr, s);
}

std::vector<StripePeak> find_stripe_peaks_with(kernels::FirstLitPixel first_lit, const cv::Mat& bgr,
                                               const LaserExtractSettings& s) {
  std::vector<StripePeak> peaks;
  if (!is_bgr8(bgr)) return peaks;
  // 1. The lit pixels, row by row in the image's memory order (the SIMD kernel streams over the
  // unlit rows; OpenCV's split / max / findNonZero were measured slower here: each call pays its
  // thread pool's start-up on a 640 x 480 frame).
  const int rows = bgr.rows, cols = bgr.cols;
  std::vector<int> count(cols, 0);
  std::vector<std::pair<int, int>> lit;  // (column, row), in row order
  for (int y = 0; y < rows; ++y) {
    const unsigned char* row = bgr.ptr<unsigned char>(y);
    for (int x = first_lit(row, cols, 0, s.red_threshold); x < cols; x = first_lit(row, cols, x + 1, s.red_threshold))
      lit.emplace_back(x, y);
  }
  if (lit.empty()) return peaks;
  // 2. Counting sort by column keeps rows ascending within a column.
  for (const auto& [x, y] : lit) ++count[x];
  std::vector<int> start(cols + 1, 0);
  for (int x = 0; x < cols; ++x) start[x + 1] = start[x] + count[x];
  std::vector<int> by_column(lit.size());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (const auto& [x, y] : lit) by_column[fill[x]++] = y;
  }
  // 3. Per column, the same runs as the reference: each starts at the next lit pixel at or after
  // where the last run ended.
  for (int x = 0; x < cols; ++x) {
    int y = 0;
    for (int c = start[x]; c < start[x + 1]; ++c)
      if (by_column[c] >= y) y = take_run(bgr, x, by_column[c], s, peaks);
  }
  return peaks;
}

std::vector<StripePeak> find_stripe_peaks_ref(const cv::Mat& bgr, const LaserExtractSettings& s) {
  std::vector<StripePeak> peaks;
  if (!is_bgr8(bgr)) return peaks;
  // Per column, each run of red dominance above threshold gives one peak: its dominance-weighted
  // centroid.
  for (int x = 0; x < bgr.cols; ++x) {
    int y = 0;
    while (y < bgr.rows) {
      if (dominance(bgr, y, x) < s.red_threshold) {
        ++y;
        continue;
      }
      y = take_run(bgr, x, y, s, peaks);
    }
  }
  return peaks;
}

void check_frame_peaks(size_t peaks, int width, size_t frame, const std::string& file) {
  const std::int64_t most = std::int64_t(kMaxLaserPeaksPerColumn) * width;
  if (std::int64_t(peaks) > most)
    throw InputError("laser.frames[" + std::to_string(frame) + "] (" + file + ")",
                     std::to_string(peaks) + " lit stripe peaks, over the limit of " + std::to_string(most) + " (" +
                         std::to_string(kMaxLaserPeaksPerColumn) + " a column): not a laser line (stripes or a red scene?)");
}

void triangulate_frame(const std::vector<StripePeak>& peaks, const CameraModel& cam,
                       const Eigen::Vector4d& plane, const Pose& camera_from_world, int frame,
                       double table_tolerance, LaserSurface& out) {
  if (peaks.empty()) return;
  std::vector<Eigen::Vector2d> px;
  px.reserve(peaks.size());
  for (const auto& p : peaks) px.emplace_back(p.u, p.v);
  const std::vector<Eigen::Vector2d> norm = undistort_pixels(cam, px);
  const Pose world_from_camera = rigid_inverse(camera_from_world);
  const Eigen::Vector3d eye = world_from_camera.topRightCorner<3, 1>();
  const Eigen::Vector3d n = plane.head<3>();
  for (size_t i = 0; i < norm.size(); ++i) {
    const Eigen::Vector2d& q = norm[i];
    const Eigen::Vector3d ray(q.x(), q.y(), 1.0);
    const double denom = n.dot(ray);
    // A ray nearly in the light plane gives no depth; skip it (grazing angle under ~1 degree).
    if (std::abs(denom) < 1e-2 * ray.norm()) continue;
    const double t = -plane[3] / denom;
    if (t <= 0) continue;  // behind the camera
    const Eigen::Vector3d world = transform_point(world_from_camera, t * ray);
    if (!world.allFinite()) continue;  // no depth: a NaN would index the laser carve's bands
    LaserPoint lp{world, eye, frame, float(peaks[i].u), float(peaks[i].v), peaks[i].v_first, peaks[i].v_last};
    (world.z() < table_tolerance ? out.table : out.surface).push_back(lp);
  }
}

LaserSurface extract_laser_surface(const Capture& capture, const LaserExtractSettings& s) {
  LaserSurface out;
  if (!capture.laser) return out;
  const Laser& laser = *capture.laser;
  if (std::abs(laser.plane_in_camera[3]) < 1e-6)
    throw PipelineError("laser.plane_in_camera: the light plane passes through the camera centre, so every "
                        "camera ray is parallel to it; check the laser calibration");
  for (size_t i = 0; i < laser.frames.size(); ++i) {
    const View& f = laser.frames[i];
    if (f.image.empty())
      throw PipelineError("laser.frames[" + std::to_string(i) + "] (" + f.image_file + "): image not decoded");
    const std::vector<StripePeak> peaks = find_stripe_peaks(f.image, s);
    check_frame_peaks(peaks.size(), f.image.cols, i, f.image_file);
    triangulate_frame(peaks, capture.camera_of(f), laser.plane_in_camera, f.camera_from_world, int(i),
                      s.table_tolerance, out);
    if (std::int64_t(out.surface.size() + out.table.size()) > kMaxLaserPoints)
      throw InputError("laser.frames", "over " + std::to_string(kMaxLaserPoints) + " lit points in the capture's frames");
  }
  return out;
}

}  // namespace beamgrasp
