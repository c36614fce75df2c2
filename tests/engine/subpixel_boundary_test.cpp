// The sub-pixel boundary (engine/silhouette/silhouette_boundary.hpp, subpixel_boundary) against analytic
// silhouettes: an anti-aliased disc under uneven light, whose boundary points must lie on the true
// circle to a small fraction of a pixel where the mask's pixel squares are off by up to half a
// pixel; and a sphere seen from above, whose beams the contour carve must end on the exact cone.
// Also the contract every boundary keeps (closed curves) and the model it carves on the rig.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/carve/beam_volume.hpp"
#include "engine/carve/view_contour.hpp"
#include "eval/evaluate.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "engine/silhouette/silhouette_boundary.hpp"
#include "io/capture_io.hpp"
#include "tests/engine/boundary_checks.hpp"

using namespace beamgrasp;

namespace {

// A disc of radius r px centred at (cx, cy), box-filtered over 16 x 16 samples a pixel, on a pad
// whose grey rises to the right and an object whose grey rises downwards, with seeded noise.
cv::Mat render_disc(int w, int h, double cx, double cy, double r, double noise, unsigned seed) {
  cv::Mat img(h, w, CV_8U);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  constexpr int ss = 16;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int hits = 0;
      const double dx0 = x - cx, dy0 = y - cy;
      if (std::abs(std::hypot(dx0, dy0) - r) > 1.5) {
        hits = std::hypot(dx0, dy0) < r ? ss * ss : 0;
      } else {
        for (int j = 0; j < ss; ++j)
          for (int i = 0; i < ss; ++i) {
            const double px = x - 0.5 + (i + 0.5) / ss, py = y - 0.5 + (j + 0.5) / ss;
            hits += std::hypot(px - cx, py - cy) < r;
          }
      }
      const double cov = double(hits) / (ss * ss);
      const double pad = 30.0 + 0.08 * x, object = 140.0 + 0.2 * y;
      img.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(pad + cov * (object - pad) + n(rng));
    }
  return img;
}

struct RadialError {
  double mean = 0, mean_abs = 0, worst = 0;
};
RadialError radial_error(const BoundarySegments& s, double cx, double cy, double r) {
  RadialError e;
  for (size_t k = 0; k < s.size(); ++k) {
    const double d = std::hypot(s.x0[k] - cx, s.y0[k] - cy) - r;
    e.mean += d;
    e.mean_abs += std::abs(d);
    e.worst = std::max(e.worst, std::abs(d));
  }
  e.mean /= double(s.size());
  e.mean_abs /= double(s.size());
  return e;
}

}  // namespace

TEST(SubpixelBoundary, LiesOnAnAntiAliasedDiscUnderUnevenLight) {
  // Three discs, placed off the pixel grid differently; noise of 2 grey levels.
  const double discs[3][3] = {{160.37, 120.81, 50.3}, {101.5, 130.25, 23.7}, {200.1, 99.9, 71.45}};
  for (int k = 0; k < 3; ++k) {
    const double cx = discs[k][0], cy = discs[k][1], r = discs[k][2];
    const cv::Mat img = render_disc(320, 240, cx, cy, r, 2.0, 11u + unsigned(k));
    const Silhouette sil = extract_silhouette(img, {}, "disc");
    ASSERT_FALSE(sil.coverage.empty());
    const BoundarySegments sub = subpixel_boundary(sil.mask, sil.coverage, OutsideImage::Carve);
    const BoundarySegments squares = pixel_boundary(sil.mask, OutsideImage::Carve);
    const BoundarySegments halfway = subpixel_boundary(sil.mask, cv::Mat(), OutsideImage::Carve);
    testing_checks::expect_closed_curves(sub, 1.5, "disc " + std::to_string(k));
    const RadialError es = radial_error(sub, cx, cy, r), ep = radial_error(squares, cx, cy, r),
                      eh = radial_error(halfway, cx, cy, r);
    std::printf("disc %d: sub-pixel mean %+.3f |%.3f| worst %.3f; pixel squares %+.3f |%.3f|; half way %+.3f |%.3f|\n",
                k, es.mean, es.mean_abs, es.worst, ep.mean, ep.mean_abs, eh.mean, eh.mean_abs);
    EXPECT_LE(std::abs(es.mean), 0.05) << "disc " << k;
    EXPECT_LE(es.mean_abs, 0.04) << "disc " << k;
    EXPECT_LE(es.worst, 0.2) << "disc " << k;
    // The mask alone cannot do it: its squares' corners, or the half-way crossings, stray further.
    EXPECT_GE(ep.mean_abs, 5 * es.mean_abs) << "disc " << k;
    EXPECT_GE(eh.mean_abs, 5 * es.mean_abs) << "disc " << k;
  }
}

TEST(SubpixelBoundary, AMarginGrowsTheSharesWithTheMask) {
  // The rig's cycle grows its silhouettes by 2 px: the shares grow with them, so the sub-pixel
  // boundary moves out by the margin and stays consistent with the grown mask.
  const double cx = 160.37, cy = 120.81, r = 50.3;
  const cv::Mat img = render_disc(320, 240, cx, cy, r, 2.0, 11u);
  SilhouetteSettings grown;
  grown.margin_px = 2;
  const Silhouette s0 = extract_silhouette(img, {}, "disc"), s2 = extract_silhouette(img, grown, "disc");
  ASSERT_FALSE(s2.coverage.empty());
  cv::Mat dilated;
  cv::dilate(s0.mask, dilated, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
  EXPECT_EQ(cv::countNonZero(dilated != s2.mask), 0);
  cv::Mat half = s2.coverage >= 0.5f;
  EXPECT_EQ(cv::countNonZero(half != s2.mask), 0);
  const RadialError e = radial_error(subpixel_boundary(s2.mask, s2.coverage, OutsideImage::Carve), cx, cy, r);
  std::printf("margin 2: mean %+.3f |%.3f| worst %.3f px from the true circle\n", e.mean, e.mean_abs, e.worst);
  EXPECT_GT(e.mean, 1.8);
  EXPECT_LT(e.mean, 2.3);
}

TEST(SubpixelBoundary, ClosesIntoCurvesOnRandomMasksAndCoverage) {
  // Random masks (checkerboard corners everywhere) with random shares, also inconsistent ones (a
  // set pixel whose share says pad), in both outside modes: every end point is met an even number
  // of times with identical bits.
  std::mt19937 rng(5);
  cv::Mat mask(50, 70, CV_8U), coverage(50, 70, CV_32F);
  cv::randu(mask, 0, 2);
  mask *= 255;
  cv::randu(coverage, -0.3, 1.0);
  for (OutsideImage outside : {OutsideImage::Carve, OutsideImage::Keep})
    for (const cv::Mat& c : {coverage, cv::Mat()}) {
      const BoundarySegments s = subpixel_boundary(mask, c, outside);
      EXPECT_GT(s.size(), 100u);
      EXPECT_EQ(s.infinity_inside, outside == OutsideImage::Keep);
      testing_checks::expect_closed_curves(s, 1.5, outside == OutsideImage::Keep ? "keep" : "carve");
    }
}

namespace {

// A sphere (centre c, radius r, world mm) seen by `cam` at `pose`: each pixel's grey from 16 x 16
// rays through the lens, on a pad of grey 35 with the sphere at 160, with seeded noise.
cv::Mat render_sphere(const CameraModel& cam, const Pose& pose, const Eigen::Vector3d& c, double r, unsigned seed) {
  const Eigen::Vector3d cc = (pose * c.homogeneous()).head<3>();
  const double cos_rim = std::sqrt(1.0 - r * r / cc.squaredNorm());
  const Eigen::Vector3d axis = cc.normalized();
  auto in_cone = [&](const Eigen::Vector2d& q) { return Eigen::Vector3d(q.x(), q.y(), 1.0).normalized().dot(axis) > cos_rim; };
  std::vector<Eigen::Vector2d> centres;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) centres.emplace_back(x, y);
  const std::vector<Eigen::Vector2d> rays = undistort_pixels(cam, centres);
  const double pixel_angle = 1.0 / cam.fx();
  cv::Mat img(cam.height, cam.width, CV_8U);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 2.0);
  constexpr int ss = 16;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector2d& q = rays[size_t(y) * cam.width + x];
      const double angle = std::acos(std::clamp(Eigen::Vector3d(q.x(), q.y(), 1.0).normalized().dot(axis), -1.0, 1.0));
      double cov;
      if (std::abs(angle - std::acos(cos_rim)) > 2.0 * pixel_angle) {
        cov = in_cone(q) ? 1.0 : 0.0;
      } else {
        std::vector<Eigen::Vector2d> sub;
        for (int j = 0; j < ss; ++j)
          for (int i = 0; i < ss; ++i) sub.emplace_back(x - 0.5 + (i + 0.5) / ss, y - 0.5 + (j + 0.5) / ss);
        int hits = 0;
        for (const auto& s : undistort_pixels(cam, sub)) hits += in_cone(s);
        cov = double(hits) / (ss * ss);
      }
      img.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(35.0 + cov * 125.0 + noise(rng));
    }
  return img;
}

}  // namespace

TEST(SubpixelBoundary, TheContourCarveEndsBeamsOnTheSpheresExactCone) {
  // One view through the rig's lens, looking down from 275 mm at a 22 mm sphere. Every beam end the
  // contour carve puts must lie on the sphere's cone of tangent rays: its angle off the cone,
  // times the focal length, is its distance in pixels from the true silhouette.
  const CameraModel cam = default_camera(true);
  const Eigen::Vector3d eye(10, -20, 300), c(5, -3, 25);
  const double r = 22;
  const Pose pose = look_at(eye, c);
  const cv::Mat img = render_sphere(cam, pose, c, r, 3);
  const Silhouette sil = extract_silhouette(img, {}, "sphere");
  ASSERT_FALSE(sil.coverage.empty());
  Workspace ws;
  const BeamModel m = make_beam_model(ws, 2.0);
  const double rim = std::asin(r / (c - eye).norm());
  struct Ends {
    double mean = 0, mean_abs = 0, worst = 0;
    int ends = 0;
  };
  auto carve_with = [&](const cv::Mat& coverage) {
    const ViewContour vc = view_contour(cam, pose, sil.mask, OutsideImage::Carve, m, 1.0, coverage);
    BeamData d(m);
    carve_view_contour(m, vc, CarveSettings{}, d);
    Ends e;
    for (int b = 0; b < m.beam_count(); ++b) {
      const kernels::BeamLine line = m.line(b);
      const Eigen::Vector3d origin(line.origin[0], line.origin[1], line.origin[2]);
      for (int k = 0; k < 2 * d.count[b]; ++k) {
        const Eigen::Vector3d p = origin + d.of(b)[k] * Eigen::Vector3d::Unit(line.axis);
        const double off = (std::acos((p - eye).normalized().dot((c - eye).normalized())) - rim) * cam.fx();
        e.mean += off;
        e.mean_abs += std::abs(off);
        e.worst = std::max(e.worst, std::abs(off));
        ++e.ends;
      }
    }
    e.mean /= e.ends;
    e.mean_abs /= e.ends;
    return e;
  };
  const Ends sub = carve_with(sil.coverage), squares = carve_with(cv::Mat());
  std::printf("%d beam ends: sub-pixel %+.3f |%.3f| worst %.3f px; pixel squares %+.3f |%.3f| worst %.3f px\n", sub.ends,
              sub.mean, sub.mean_abs, sub.worst, squares.mean, squares.mean_abs, squares.worst);
  EXPECT_GT(sub.ends, 500);
  EXPECT_LE(std::abs(sub.mean), 0.05);
  EXPECT_LE(sub.mean_abs, 0.04);
  EXPECT_LE(sub.worst, 0.2);
  EXPECT_GE(squares.mean_abs, 5 * sub.mean_abs);
}

// The trace skips runs of eight uniform cells at once, counted from the left of the region's
// bounding box: wherever that grid of eight falls against the region, its segments are the same.
// The box's left edge is moved by a lone pixel on the top row; the region is random blobs with
// holes and single pixels, inside bytes of several values (only "not 0" counts), random shares.
TEST(SubpixelBoundary, TheSegmentsDoNotDependOnWhereTheSkippedRunsFall) {
  std::mt19937 rng(7);
  cv::Mat mask(64, 110, CV_8U, cv::Scalar(0));
  for (int k = 0; k < 12; ++k)
    cv::circle(mask, cv::Point(28 + int(rng() % 70), 14 + int(rng() % 40)), 2 + int(rng() % 9),
               cv::Scalar(k % 3 == 0 ? 0 : 1 + double(rng() % 255)), -1);
  for (int k = 0; k < 30; ++k) mask.at<uint8_t>(8 + int(rng() % 50), 22 + int(rng() % 80)) ^= 200;
  cv::Mat coverage(mask.size(), CV_32F);
  cv::randu(coverage, -0.2, 1.0);
  // The region's segments, below the lone pixel's, sorted.
  auto region_segments = [&](int lone_x) {
    cv::Mat m = mask.clone();
    m.at<uint8_t>(0, lone_x) = 255;
    const BoundarySegments s = subpixel_boundary(m, coverage, OutsideImage::Carve);
    std::vector<std::array<double, 4>> out;
    for (size_t i = 0; i < s.size(); ++i)
      if (s.y0[i] > 2 && s.y1[i] > 2) out.push_back({s.x0[i], s.y0[i], s.x1[i], s.y1[i]});
    std::sort(out.begin(), out.end());
    return out;
  };
  const auto first = region_segments(0);
  ASSERT_GT(first.size(), 200u);
  for (int lone_x = 1; lone_x <= 9; ++lone_x) {
    const auto other = region_segments(lone_x);
    ASSERT_EQ(other.size(), first.size()) << "lone pixel at " << lone_x;
    for (size_t i = 0; i < other.size(); ++i)
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(other[i][c], first[i][c], 1e-9) << "lone pixel at " << lone_x;
  }
}
