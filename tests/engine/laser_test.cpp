// The laser stripe on a plate at a known height triangulates back to that height; the fast stripe
// search equals its reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "base/error.hpp"
#include "engine/laser/laser.hpp"
#include "io/capture_io.hpp"
#include "kernels/dispatch.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/capture_renderer.hpp"

using namespace beamgrasp;

TEST(LaserSurface, PlateAtKnownHeightTriangulatesToItsHeight) {
  const double height = 12.0;
  const TriangleMesh plate = sim::make_box(100, 100, height);
  sim::SimRigSettings s;
  s.plan.azimuths_deg.clear();  // views are not needed here
  s.plan.laser_spacing = 2.0;
  const sim::SimCapture sim = sim::simulate_capture(plate, Pose::Identity(), s);
  const LaserSurface surf = extract_laser_surface(sim.capture);
  std::vector<double> err;
  for (const auto& p : surf.surface) {
    // Stay clear of the plate's edges, where the stripe meets the sides.
    if (std::abs(p.world.x()) > 45 || std::abs(p.world.y()) > 45) continue;
    err.push_back(std::abs(p.world.z() - height));
  }
  ASSERT_GT(err.size(), 1000u);
  double mean = 0;
  for (double e : err) mean += e;
  mean /= err.size();
  std::sort(err.begin(), err.end());
  const double p95 = err[size_t(0.95 * (err.size() - 1))];
  EXPECT_LT(mean, 0.05) << "mean |z - h| over " << err.size() << " points";
  EXPECT_LT(p95, 0.15);
  // The pad around the plate is seen as table.
  EXPECT_GT(surf.table.size(), 100u);
}

TEST(LaserSurface, PlaneThroughTheCameraCentreIsAnError) {
  Capture c;
  c.camera = default_camera(false);
  Laser l;
  l.plane_in_camera = Eigen::Vector4d(1, 0, 0, 0);
  c.laser = l;
  EXPECT_THROW(extract_laser_surface(c), PipelineError);
}

// The fast stripe search, with every kernel variant the CPU supports, gives the reference's peaks,
// peak for peak, on every laser frame of two bundled captures and on noisy random frames (runs
// touching the image's top and bottom rows, overlong runs, several runs a column, odd widths, a
// region of a larger image so rows are not contiguous).
TEST(LaserPeaks, FastSearchEqualsTheReferenceForEveryVariant) {
  auto same = [](const std::vector<StripePeak>& a, const std::vector<StripePeak>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (a[i].u != b[i].u || a[i].v != b[i].v || a[i].strength != b[i].strength || a[i].v_first != b[i].v_first ||
          a[i].v_last != b[i].v_last)
        return false;
    return true;
  };
  const kernels::KernelSet* sets;
  const int nsets = kernels::supported_kernel_sets(&sets);
  size_t total = 0;
  for (const char* name : {"hexnut-tilted", "bracket-flat"}) {
    const Capture c = io::read_capture(std::string(BEAMGRASP_SOURCE_DIR) + "/datasets/" + name);
    for (size_t i = 0; i < c.laser->frames.size(); ++i) {
      const auto ref = find_stripe_peaks_ref(c.laser->frames[i].image);
      ASSERT_TRUE(same(find_stripe_peaks(c.laser->frames[i].image), ref)) << name << " frame " << i;
      for (int k = 0; k < nsets; ++k)
        ASSERT_TRUE(same(find_stripe_peaks_with(sets[k].first_lit_pixel, c.laser->frames[i].image), ref))
            << name << " frame " << i << " " << sets[k].name;
      total += ref.size();
    }
  }
  EXPECT_GT(total, 5000u);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    cv::Mat big(97, 131 + trial, CV_8UC3);
    cv::randu(big, cv::Scalar::all(0), cv::Scalar::all(trial % 2 ? 255 : 60));
    const cv::Mat img = trial % 3 == 0 ? big(cv::Rect(3, 2, big.cols - 7, big.rows - 5)) : big;
    const auto ref = find_stripe_peaks_ref(img);
    for (int k = 0; k < nsets; ++k)
      ASSERT_TRUE(same(find_stripe_peaks_with(sets[k].first_lit_pixel, img), ref)) << "trial " << trial << " " << sets[k].name;
  }
}
