// The laser evidence's culling grid changes no answer: on bundled captures, a point is proven empty
// through its cell's frames exactly when some frame proves it empty, at random points of the
// workspace and at points along the lines of sight and light paths (where the proofs hold).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "engine/laser.hpp"
#include "engine/laser_carve.hpp"
#include "io/capture_io.hpp"

using namespace beamgrasp;

TEST(LaserEvidence, CullingGridGivesTheAnswerOfTestingEveryFrame) {
  for (const char* name : {"bracket-tilted", "hexnut-flat"}) {
    const Capture c = io::read_capture(std::string(BEAMGRASP_SOURCE_DIR) + "/datasets/" + name);
    const LaserSurface lit = extract_laser_surface(c);
    const LaserEvidence ev = gather_laser_evidence(c, lit);
    ASSERT_FALSE(ev.frames.empty());
    const LaserCarveSettings s;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1), jitter(-1.5, 1.5);
    std::uniform_int_distribution<size_t> pick(0, lit.surface.size() - 1);
    int proven = 0, tested = 0;
    auto check = [&](const Eigen::Vector3d& p) {
      const bool ref = laser_proves_empty_ref(ev, s, p);
      ASSERT_EQ(laser_proves_empty(ev, s, p), ref) << name << " at " << p.transpose();
      proven += ref;
      ++tested;
    };
    const Eigen::Vector3d lo = c.workspace.min, span = c.workspace.max - c.workspace.min;
    for (int i = 0; i < 4000; ++i) check(lo + span.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))));
    for (int i = 0; i < 4000; ++i) {
      const LaserPoint& p = lit.surface[pick(rng)];
      const LaserEvidence::Frame& f = ev.frames[size_t(p.frame)];
      const Eigen::Vector3d apex = i % 2 && f.has_light ? f.light_origin : f.centre;
      // Mostly within 40 mm of the lit point, where the workspace is.
      const double t = 40.0 * u(rng) / (apex - p.world).norm();
      check(p.world + t * (apex - p.world) + Eigen::Vector3d(jitter(rng), jitter(rng), 0.1 * jitter(rng)));
    }
    EXPECT_GT(proven, tested / 10) << name;  // the proofs do hold at many of these points
  }
}
