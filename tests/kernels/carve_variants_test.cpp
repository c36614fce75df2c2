// Every kernel variant the CPU supports gives exactly the reference's flags and intervals, on
// seeded random scenes and hand-made cases; and carving does not depend on the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "engine/carve/beam_volume.hpp"
#include "kernels/carve.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/facet_group.hpp"
#include "tests/kernels/random_scene.hpp"
#include "tests/kernels/variants.hpp"

using namespace beamgrasp;
using namespace beamgrasp::kernels;

namespace {

// A random view of a random blob mask, with distortion, looking at the origin.
struct RandomScene {
  std::vector<std::uint8_t> mask;
  SilhouetteView view{};
  explicit RandomScene(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const CameraModel cam = test::random_camera_and_discs(rng, {150, 100, 20, 60}, mask);
    const Eigen::Vector3d eye(150 * u(rng), 150 * u(rng), 150 + 150 * std::abs(u(rng)));
    view = kernel_view(cam, look_at(eye, Eigen::Vector3d(0, 0, 10)), cv::Mat(480, 640, CV_8U, mask.data()),
                           seed % 2 ? OutsideImage::Keep : OutsideImage::Carve);
  }
};

class CarveVariant : public ::testing::TestWithParam<const KernelSet*> {};

}  // namespace

TEST_P(CarveVariant, LatticeFlagsEqualTheReferenceForEveryLength) {
  const KernelSet& k = *GetParam();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    RandomScene scene(seed);
    for (int axis = 0; axis < 3; ++axis) {
      const BeamLine beam{{3.0 * seed - 30, 17.0 - seed, 1.0 + seed}, axis, -60.0, 0.2};
      // Counts 0 .. 2W+1 for the tails (W <= 8 doubles), then a long run.
      for (int count : {0, 1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 600}) {
        std::vector<unsigned char> ref(count + 1, 7), var(count + 1, 7);
        lattice_test_ref(scene.view, beam, -5, count, ref.data());
        k.lattice_test(scene.view, beam, -5, count, var.data());
        ASSERT_EQ(ref, var) << k.name << " seed " << seed << " axis " << axis << " count " << count;
      }
    }
  }
}

TEST_P(CarveVariant, IntervalsEqualTheReference) {
  const KernelSet& k = *GetParam();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    RandomScene scene(seed);
    for (int j = -30; j <= 30; j += 3) {
      const BeamLine beam{{0, double(j), 5.0 + seed}, seed % 2 ? 0 : 1, -60.0, 0.2};
      const double in[] = {-60, -20, -15, 60};
      double a[32], b[32];
      IntervalBuffer ra{a, 16}, rb{b, 16};
      const int sa = carve_beam_ref(scene.view, beam, {in, 2}, {}, ra);
      const int sb = carve_beam_with(k.lattice_test, scene.view, beam, {in, 2}, {}, rb);
      const int na = ra.count, nb = rb.count;
      ASSERT_EQ(sa, sb);
      ASSERT_EQ(na, nb) << k.name;
      for (int i = 0; i < 2 * na; ++i) ASSERT_EQ(a[i], b[i]) << k.name << " seed " << seed;
    }
  }
}

TEST_P(CarveVariant, HandMadeCases) {
  const KernelSet& k = *GetParam();
  RandomScene scene(3);
  // Behind the camera, entirely outside the image, zero length.
  for (const BeamLine beam : {BeamLine{{0, 0, 5000}, 0, -60, 0.2}, BeamLine{{0, 5000, 10}, 0, -60, 0.2}}) {
    std::vector<unsigned char> ref(40), var(40);
    lattice_test_ref(scene.view, beam, 0, 40, ref.data());
    k.lattice_test(scene.view, beam, 0, 40, var.data());
    EXPECT_EQ(ref, var) << k.name;
  }
  double out[4];
  IntervalBuffer none{out, 2, 5};
  EXPECT_EQ(carve_beam_with(k.lattice_test, scene.view, BeamLine{{0, 0, 10}, 0, -60, 0.2}, {}, {}, none), kCarveOk);
  EXPECT_EQ(none.count, 0);
}

INSTANTIATE_TEST_SUITE_P(Supported, CarveVariant, ::testing::ValuesIn(beamgrasp::test::supported_variants()),
                         beamgrasp::test::VariantName{});

TEST(CarveThreads, ResultDoesNotDependOnTheThreadCount) {
  Workspace ws;
  const BeamModel m = make_beam_model(ws, 2.0);
  RandomScene scene(5);
  BeamData one(m), two(m);
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    carve_view(m, scene.view, {}, one);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    carve_view(m, scene.view, {}, two);
  }
  EXPECT_EQ(one.count, two.count);
  for (int b = 0; b < m.beam_count(); ++b)
    ASSERT_TRUE(std::equal(one.of(b), one.of(b) + 2 * one.count[b], two.of(b))) << "beam " << b;
  EXPECT_GT(one.non_empty(), 0);
}

TEST_P(CarveVariant, FacetGroupingEqualsTheReference) {
  const KernelSet& k = *GetParam();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int n : {0, 1, 2, 3, 7, 8, 9, 16, 17, 500}) {
      std::vector<double> nx(n), ny(n), nz(n), d(n);
      for (int i = 0; i < n; ++i) {
        // Clustered normals so that many facets join.
        Eigen::Vector3d v(g(rng) * 0.1 + (i % 3 == 0), g(rng) * 0.1 + (i % 3 == 1), g(rng) * 0.1 + (i % 3 == 2));
        v.normalize();
        nx[i] = v.x();
        ny[i] = v.y();
        nz[i] = v.z();
        d[i] = g(rng) * 2.0;
      }
      std::vector<int> a(n), b(n);
      const int pa = group_facets_ref(nx.data(), ny.data(), nz.data(), d.data(), n, std::cos(0.2), 1.5, a.data());
      const int pb = group_facets_with(k.facet_join, nx.data(), ny.data(), nz.data(), d.data(), n, std::cos(0.2), 1.5,
                                       b.data());
      ASSERT_EQ(pa, pb) << k.name;
      ASSERT_EQ(a, b) << k.name << " n " << n;
    }
  }
}
