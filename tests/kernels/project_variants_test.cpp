// Every variant of the along-axis projection gives the reference's values bit for bit: seeded
// random cameras with strong distortion, points along each axis, in front of and behind low
// cameras, every count from 0 to past two AVX-512 vectors (the tails).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "engine/core/camera.hpp"
#include "engine/core/pose.hpp"
#include "kernels/camera_project.hpp"
#include "tests/kernels/variants.hpp"

using namespace beamgrasp;

namespace {

class ProjectVariant : public ::testing::TestWithParam<const kernels::KernelSet*> {};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_P(ProjectVariant, AlongAxisEqualsTheReferenceBitForBit) {
  const kernels::ProjectAlongAxis project = GetParam()->project_along_axis;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  int in_front = 0, behind = 0;
  for (int scene = 0; scene < 30; ++scene) {
    CameraModel cam = default_camera(true);
    cam.dist = {0.3 * u(rng), 0.2 * u(rng), 0.003 * u(rng), 0.003 * u(rng), 0.05 * u(rng)};
    // Low cameras put some points behind them.
    const Eigen::Vector3d eye(150 * u(rng), 150 * u(rng), scene % 3 == 0 ? 20 + 10 * u(rng) : 250 + 50 * u(rng));
    const kernels::ProjectionCamera pc = projection_camera(cam, look_at(eye, Eigen::Vector3d(0, 0, 0)));
    for (int axis = 0; axis < 3; ++axis)
      for (int n = 0; n <= 2 * 8 + 3; ++n) {
        const double origin[3] = {60 * u(rng), 60 * u(rng), 30 + 30 * u(rng)};
        std::vector<double> s(n);
        for (auto& x : s) x = 120 * u(rng);
        std::vector<double> ru(n), rv(n), rr(n), vu(n), vv(n), vr(n);
        std::vector<unsigned char> rf(n), vf(n);
        kernels::project_along_axis_ref(pc, origin, axis, s.data(), n, 1.0, ru.data(), rv.data(), rr.data(), rf.data());
        project(pc, origin, axis, s.data(), n, 1.0, vu.data(), vv.data(), vr.data(), vf.data());
        for (int k = 0; k < n; ++k) {
          ASSERT_EQ(vf[size_t(k)], rf[size_t(k)]) << "scene " << scene << " axis " << axis << " n " << n << " k " << k;
          if (!rf[size_t(k)]) {
            ++behind;
            continue;
          }
          ++in_front;
          ASSERT_TRUE(same_bits(vu[size_t(k)], ru[size_t(k)]) && same_bits(vv[size_t(k)], rv[size_t(k)]) &&
                      same_bits(vr[size_t(k)], rr[size_t(k)]))
              << "scene " << scene << " axis " << axis << " n " << n << " k " << k;
        }
      }
  }
  EXPECT_GT(in_front, 1000);
  EXPECT_GT(behind, 50);
}

INSTANTIATE_TEST_SUITE_P(Kernels, ProjectVariant, ::testing::ValuesIn(beamgrasp::test::supported_variants()),
                         beamgrasp::test::VariantName{});
