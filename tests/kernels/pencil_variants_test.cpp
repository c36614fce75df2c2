// Every variant of the pencil angles (kernels/contour_carve.hpp) gives the reference's angles bit
// for bit and its degenerate flags: seeded pencils, points from near the pencil's axis (degenerate)
// to far off the image, the axis' own point exactly, and every count from 0 to past two AVX-512
// vectors (the tails). Each set other than the reference runs its own SIMD code, not the
// reference's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "kernels/contour_carve.hpp"
#include "tests/kernels/variants.hpp"

using namespace beamgrasp;

namespace {

class PencilAngleVariant : public ::testing::TestWithParam<const kernels::KernelSet*> {};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_P(PencilAngleVariant, EqualsTheReferenceBitForBit) {
  const kernels::KernelSet& k = *GetParam();
  if (std::string(k.name) != "reference") EXPECT_NE(k.pencil_angles, &kernels::pencil_angles_ref) << k.name;
  std::mt19937 rng(71);
  std::uniform_real_distribution<double> u(-1, 1);
  int degenerate = 0, behind = 0;
  for (int pencil = 0; pencil < 60; ++pencil) {
    // An axis d and e1, e2 across it, as ViewContour::bin_stack makes them.
    const Eigen::Vector3d d = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
    const double E1[3] = {e1.x(), e1.y(), e1.z()}, E2[3] = {e2.x(), e2.y(), e2.z()};
    for (int n = 0; n <= 19; ++n) {
      std::vector<double> x(static_cast<size_t>(n)), y(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) {
        if (i % 7 == 3 && std::abs(d.z()) > 1e-3) {  // on the pencil's axis, and a hair off it
          const double off = i % 14 == 3 ? 0.0 : 1e-14 * u(rng);
          x[size_t(i)] = d.x() / d.z() + off;
          y[size_t(i)] = d.y() / d.z();
        } else {
          const double reach = i % 5 == 4 ? 20.0 : 1.0;
          x[size_t(i)] = reach * u(rng);
          y[size_t(i)] = reach * u(rng);
        }
      }
      std::vector<double> ar(static_cast<size_t>(n)), av(static_cast<size_t>(n));
      std::vector<unsigned char> dr(static_cast<size_t>(n)), dv(static_cast<size_t>(n));
      kernels::pencil_angles_ref(E1, E2, x.data(), y.data(), n, ar.data(), dr.data());
      k.pencil_angles(E1, E2, x.data(), y.data(), n, av.data(), dv.data());
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(dr[size_t(i)], dv[size_t(i)]) << k.name << " pencil " << pencil << " point " << i << " of " << n;
        ASSERT_TRUE(same_bits(ar[size_t(i)], av[size_t(i)]))
            << k.name << " pencil " << pencil << " point " << i << ": " << ar[size_t(i)] << " " << av[size_t(i)];
        degenerate += dr[size_t(i)];
        behind += std::abs(ar[size_t(i)]) > 1.0;
      }
    }
  }
  // Both kinds of point, and angles on both sides of e1, were met.
  EXPECT_GT(degenerate, 20);
  EXPECT_GT(behind, 1000);
}

TEST(PencilAngle, TheReferenceIsMonotonicInTheTrueAngle) {
  const double e1[3] = {1, 0, 0}, e2[3] = {0, 1, 0};
  std::vector<double> x, y;
  for (int i = 0; i < 720; ++i) {
    const double t = -M_PI + (i + 0.5) * M_PI / 360;
    x.push_back(std::cos(t));
    y.push_back(std::sin(t));
  }
  std::vector<double> a(x.size());
  std::vector<unsigned char> deg(x.size());
  // (x, y, 1) . e1 = x: the points' own angle about the z axis.
  kernels::pencil_angles_ref(e1, e2, x.data(), y.data(), int(x.size()), a.data(), deg.data());
  for (size_t i = 1; i < a.size(); ++i) EXPECT_LT(a[i - 1], a[i]) << i;
  EXPECT_GT(a.front(), -2.0);
  EXPECT_LT(a.back(), 2.0);
}

INSTANTIATE_TEST_SUITE_P(Supported, PencilAngleVariant, ::testing::ValuesIn(beamgrasp::test::supported_variants()),
                         beamgrasp::test::VariantName{});
