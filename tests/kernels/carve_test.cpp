// The carving reference on hand-made cases: its documented semantics.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "engine/carve/beam_volume.hpp"
#include "kernels/carve.hpp"
#include "kernels/lattice_runs.hpp"

using namespace beamgrasp;
using namespace beamgrasp::kernels;

namespace {

// A camera 300 mm above the origin looking down, no distortion, and a mask of a band of columns.
struct Fixture {
  std::vector<std::uint8_t> mask = std::vector<std::uint8_t>(640 * 480, 0);
  SilhouetteView view{};
  Fixture() {
    const CameraModel cam = default_camera(false);
    view = kernel_view(cam, look_at(Eigen::Vector3d(0, 0, 300), Eigen::Vector3d::Zero()),
                           cv::Mat(480, 640, CV_8U, mask.data()), OutsideImage::Carve);
  }
  void fill_columns(int u0, int u1) {
    for (int v = 0; v < 480; ++v)
      for (int u = u0; u <= u1; ++u) mask[v * 640 + u] = 255;
  }
};

BeamLine x_beam(double y, double z) { return BeamLine{{0, y, z}, 0, -60.0, 0.2}; }

std::vector<double> carve(const SilhouetteView& v, const BeamLine& b, std::vector<double> in, int single = 0) {
  double out[32];
  IntervalBuffer carved{out, 16};
  carve_beam_ref(v, b, {in.data(), int(in.size() / 2)}, {0.02, single != 0}, carved);
  return std::vector<double>(out, out + 2 * carved.count);
}

}  // namespace

TEST(CarveRef, BeamEntirelyOutsideIsCarvedAway) {
  Fixture f;
  EXPECT_TRUE(carve(f.view, x_beam(0, 10), {-60, 60}).empty());
}

TEST(CarveRef, BeamOnASilhouetteEdgeEndsWithinTolerance) {
  Fixture f;
  f.fill_columns(320, 639);  // x >= about 0 at z = 10 (u = cx + f x / 290)
  const auto iv = carve(f.view, x_beam(0, 10), {-60, 60});
  ASSERT_EQ(iv.size(), 2u);
  // Pixel 320 covers u >= 319.5 rounded: x = (319.5 - 319.5) * 290 / 1150 = 0.
  EXPECT_NEAR(iv[0], 0.0, 0.03);
  EXPECT_LE(iv[0], 0.0 + 1e-9);  // the end sits on the bracket's outside bound
  EXPECT_DOUBLE_EQ(iv[1], 60.0);
}

TEST(CarveRef, GapSplitsTheIntervalUnlessPaperMode) {
  Fixture f;
  f.fill_columns(200, 280);
  f.fill_columns(360, 440);
  EXPECT_EQ(carve(f.view, x_beam(0, 10), {-60, 60}).size(), 4u);
  const auto paper = carve(f.view, x_beam(0, 10), {-60, 60}, 1);
  ASSERT_EQ(paper.size(), 2u);
  EXPECT_LT(paper[0], -20);
  EXPECT_GT(paper[1], 20);
}

TEST(CarveRef, BehindTheCameraAndZeroLengthAreCarved) {
  Fixture f;
  f.fill_columns(0, 639);
  EXPECT_TRUE(carve(f.view, x_beam(0, 400), {-60, 60}).empty());  // above the camera, looking down
  EXPECT_TRUE(carve(f.view, x_beam(0, 10), {}).empty());
}

TEST(CarveRef, OutsideImagePolicy) {
  Fixture f;
  f.fill_columns(0, 639);
  // At z = 10 the image spans |x| < 80 mm; a beam out to 120 mm runs off it.
  auto carve_policy = [&](int keep) {
    SilhouetteView v = f.view;
    v.outside_keep = keep;
    return carve(v, BeamLine{{0, 0, 10}, 0, -120, 0.2}, {-120, 120});
  };
  const auto carved = carve_policy(0), kept = carve_policy(1);
  ASSERT_EQ(carved.size(), 2u);
  EXPECT_GT(carved[0], -85);
  EXPECT_LT(carved[1], 85);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_DOUBLE_EQ(kept[0], -120);
  EXPECT_DOUBLE_EQ(kept[1], 120);
}

TEST(CarveRef, IntersectIntervals) {
  const double a[] = {0, 2, 3, 6}, b[] = {1, 4, 5, 7};
  double out[8];
  ASSERT_EQ(intersect_intervals(a, 2, b, 2, out, 4), 3);
  EXPECT_EQ(std::vector<double>(out, out + 6), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(intersect_intervals(a, 2, b, 2, out, 2), -1);
}

// The inline nearest-pixel rounding is std::lround's: at halves of both signs, one ulp either side
// of them, and on random values over the range the kernels allow (|x| < 1e6).
TEST(NearestInt, EqualsLround) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 ? u(rng) : u(rng) * 1e-4;
    ASSERT_EQ(kernels::nearest_int(x), std::lround(x)) << x;
  }
  for (long n = -2000; n <= 2000; ++n)
    for (double x : {n + 0.5, n - 0.5, double(n)})
      for (double y : {x, std::nextafter(x, -1e9), std::nextafter(x, 1e9)}) ASSERT_EQ(kernels::nearest_int(y), std::lround(y)) << y;
  EXPECT_EQ(kernels::nearest_int(0.49999999999999994), 0);
  EXPECT_EQ(kernels::nearest_int(-0.49999999999999994), 0);
  EXPECT_EQ(kernels::nearest_int(999999.5), 1000000);
}

// The runs-to-intervals bookkeeping both carvers share (kernels/lattice_runs.hpp).
TEST(LatticeRuns, BisectionEndsWithABracketAtMostTolWide) {
  double kept = 0.0, carved = 1.0;
  bisect_boundary(kept, carved, 0.02, [](double s) { return s < 0.3; });
  EXPECT_LE(carved - kept, 0.02);
  EXPECT_LT(kept, 0.3);
  EXPECT_GE(carved, 0.3);
  // Either orientation: the kept side above the carved one.
  double k2 = 1.0, c2 = 0.0;
  bisect_boundary(k2, c2, 0.02, [](double s) { return s > 0.7; });
  EXPECT_LE(k2 - c2, 0.02);
  EXPECT_GT(k2, 0.7);
  EXPECT_LE(c2, 0.7);
}

TEST(LatticeRuns, RunListKeepsRunsInOrderAndSpansThemWhenFull) {
  double ends[4];
  RunList runs(ends, 2);
  runs.add(1, 2);
  runs.add(3, 4);
  EXPECT_FALSE(runs.overflowed());
  EXPECT_EQ(runs.count(), 2);
  EXPECT_EQ(ends[2], 3);
  runs.add(5, 6);  // no room: flagged, and the span still reaches it
  EXPECT_TRUE(runs.overflowed());
  EXPECT_EQ(runs.count(), 2);
  runs.span_all();
  EXPECT_EQ(runs.count(), 1);
  EXPECT_EQ(ends[0], 1);
  EXPECT_EQ(ends[1], 6);
  RunList none(ends, 2);
  none.span_all();
  EXPECT_EQ(none.count(), 0);
}
