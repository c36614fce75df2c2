// Every variant of the lens undistortion gives the reference's points bit for bit, and the same
// "did not converge" flags: seeded lenses from none to strong barrel and pincushion with tangential
// terms, points from the centre to far outside the calibrated field (where Newton fails), every
// count from 0 to past two AVX-512 vectors (the tails). And the reference inverts the lens.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "kernels/camera_project.hpp"
#include "kernels/undistort.hpp"
#include "tests/kernels/variants.hpp"

using namespace beamgrasp;

namespace {

class UndistortVariant : public ::testing::TestWithParam<const kernels::KernelSet*> {};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_P(UndistortVariant, EqualsTheReferenceBitForBit) {
  const kernels::KernelSet& k = *GetParam();
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> u(-1, 1);
  int converged = 0, failed = 0;
  for (int lens_no = 0; lens_no < 40; ++lens_no) {
    const double strength = lens_no < 4 ? 0.0 : 1.0;
    const kernels::LensTerms lens{strength * 0.5 * u(rng), strength * 0.3 * u(rng), strength * 0.01 * u(rng),
                                  strength * 0.01 * u(rng), strength * 0.1 * u(rng)};
    for (int n = 0; n <= 19; ++n) {
      std::vector<double> xd(static_cast<size_t>(n)), yd(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) {
        const double reach = i % 5 == 4 ? 6.0 : 1.2;  // every fifth point far outside the field
        xd[size_t(i)] = reach * u(rng);
        yd[size_t(i)] = reach * u(rng);
      }
      std::vector<double> xa(static_cast<size_t>(n)), ya(static_cast<size_t>(n)), xb(static_cast<size_t>(n)), yb(static_cast<size_t>(n));
      std::vector<unsigned char> ca(static_cast<size_t>(n)), cb(static_cast<size_t>(n));
      kernels::undistort_normalised_ref(lens, xd.data(), yd.data(), n, xa.data(), ya.data(), ca.data());
      k.undistort_normalised(lens, xd.data(), yd.data(), n, xb.data(), yb.data(), cb.data());
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(ca[size_t(i)], cb[size_t(i)]) << k.name << " lens " << lens_no << " point " << i << " of " << n;
        if (!ca[size_t(i)]) {
          ++failed;
          continue;
        }
        ++converged;
        ASSERT_TRUE(same_bits(xa[size_t(i)], xb[size_t(i)]) && same_bits(ya[size_t(i)], yb[size_t(i)]))
            << k.name << " lens " << lens_no << " point " << i << ": " << xa[size_t(i)] << " " << xb[size_t(i)];
      }
    }
  }
  // Both kinds of point were met.
  EXPECT_GT(converged, 1000);
  EXPECT_GT(failed, 10);
}

TEST(Undistort, TheReferenceInvertsTheLens) {
  // A lens like the bundled captures' (k1 -0.12, k2 0.18, small tangential terms): distort with
  // camera_to_pixel, undistort, and land back within 1e-12.
  kernels::ProjectionCamera pc{};
  pc.fx = pc.fy = 1.0;
  pc.k1 = -0.12;
  pc.k2 = 0.18;
  pc.p1 = 0.0004;
  pc.p2 = -0.0003;
  const kernels::LensTerms lens{pc.k1, pc.k2, pc.p1, pc.p2, pc.k3};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  for (int i = 0; i < 500; ++i) {
    const double c[3] = {u(rng), u(rng), 1.0};
    double xd, yd, x, y;
    kernels::camera_to_pixel(pc, c, xd, yd);
    unsigned char ok = 0;
    kernels::undistort_normalised_ref(lens, &xd, &yd, 1, &x, &y, &ok);
    ASSERT_TRUE(ok) << i;
    EXPECT_NEAR(x, c[0], 1e-12);
    EXPECT_NEAR(y, c[1], 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Supported, UndistortVariant, ::testing::ValuesIn(beamgrasp::test::supported_variants()),
                         beamgrasp::test::VariantName{});
