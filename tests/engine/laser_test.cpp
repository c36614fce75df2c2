// The laser stripe on a plate at a known height triangulates back to that height.
#include <gtest/gtest.h>

#include <algorithm>

#include "engine/errors.hpp"
#include "engine/laser.hpp"
#include "robot/sim/objects.hpp"
#include "robot/sim/rig.hpp"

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
