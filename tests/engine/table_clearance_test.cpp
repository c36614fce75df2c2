// The fingers keep clear of the table: on rendered captures of low parts that tilt their closing
// axis (tilted boxes and a bar) and of plates lying flat, every grasp the planner returns keeps the
// fingers' lowest corner at least table_margin() above the table plane, open to the grasp's
// approach opening all the way in and closed to its width, and the margin grows with the table
// error a calibration states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "robot/sim/capture_renderer.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/object_set.hpp"

using namespace beamgrasp;

namespace {

// The lowest corner of the fingers opened to `opening` with the tip at `world_from_tool`, mm above z = 0.
double lowest_finger(const Gripper& gripper, const Pose& world_from_tool, double opening) {
  double lowest = 1e30;
  for (const Box& b : finger_boxes(gripper, opening))
    for (int k = 0; k < 8; ++k) lowest = std::min(lowest, transform_point(world_from_tool, corner(b, k)).z());
  return lowest;
}

struct Scene {
  const char* name;
  TriangleMesh mesh;
  sim::PoseKind pose;
};

}  // namespace

TEST(TableClearance, EveryGraspKeepsTheOpenAndClosedFingersClearOfTheTable) {
  const Scene scenes[] = {{"box tilted", sim::sim_object("box").mesh, sim::PoseKind::Tilted},
                          {"tall box tilted", sim::sim_object("tall-box").mesh, sim::PoseKind::Tilted},
                          {"bar 70x12x12 tilted", sim::make_box(70, 12, 12), sim::PoseKind::Tilted},
                          {"plate flat", sim::sim_object("plate").mesh, sim::PoseKind::Flat}};
  const Gripper gripper;
  int grasps = 0, scenes_with_grasps = 0;
  double closest = 1e30;
  for (const Scene& scene : scenes)
    for (unsigned seed : {1u, 2u}) {
      sim::SimRigSettings rig;
      rig.render.seed = seed;
      const Pose pose = sim::object_pose(scene.mesh, scene.pose, seed);
      const ModelResult model = build_model(sim::simulate_capture(scene.mesh, pose, rig).capture, {});
      for (double table_error : {0.0, 1.5}) {
        PlanSettings ps;
        ps.top_k = 5;
        ps.table_error_mm = table_error;
        const PlanResult plan = plan_grasp(model.mesh, gripper, ps);
        scenes_with_grasps += !plan.grasps.empty();
        for (const Grasp& g : plan.grasps) {
          ++grasps;
          const std::string what = std::string(scene.name) + ", seed " + std::to_string(seed) + ", table error " +
                                   std::to_string(table_error) + " mm";
          const double open = lowest_finger(gripper, g.world_from_tool, opening_on_approach(g, gripper));
          const double closed = lowest_finger(gripper, g.world_from_tool, g.width);
          EXPECT_GE(open, table_margin(ps) - 1e-6) << what;
          EXPECT_GE(closed, table_margin(ps) - 1e-6) << what;
          // And on the way in: the approach waypoint and half way down.
          for (double back : {0.5 * ps.approach_offset, ps.approach_offset}) {
            const Pose above = g.world_from_tool * make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -back));
            EXPECT_GE(lowest_finger(gripper, above, opening_on_approach(g, gripper)), table_margin(ps) - 1e-6) << what;
          }
          if (table_error == 0.0) closest = std::min({closest, open, closed});
        }
      }
    }
  std::printf("%d grasps; the fingers at least %.2f mm above the table\n", grasps, closest);
  EXPECT_GE(scenes_with_grasps, 14);  // of 16 plans: the check must have grasps to check
}

// The calibration's table error reaches the plan: a stated 3 mm lifts every finger 3 mm further.
TEST(TableClearance, TheTableErrorRaisesTheLowestFinger) {
  const TriangleMesh bar = sim::make_box(70, 12, 12);
  const Pose pose = sim::object_pose(bar, sim::PoseKind::Tilted, 1);
  const ModelResult model = build_model(sim::simulate_capture(bar, pose, sim::SimRigSettings{}).capture, {});
  const Gripper gripper;
  double lowest[2];
  for (int k = 0; k < 2; ++k) {
    PlanSettings ps;
    ps.table_error_mm = k == 0 ? 0.0 : 3.0;
    const PlanResult plan = plan_grasp(model.mesh, gripper, ps);
    ASSERT_FALSE(plan.grasps.empty()) << plan.reason;
    const Grasp& g = plan.grasps.front();
    lowest[k] = lowest_finger(gripper, g.world_from_tool, opening_on_approach(g, gripper));
    EXPECT_GE(lowest[k], table_margin(ps) - 1e-6) << "table error " << ps.table_error_mm;
  }
  // The case: without the error the fingers come lower than the margin with it.
  EXPECT_LT(lowest[0], 4.0);
  std::printf("lowest finger %.2f mm, with a 3 mm table error %.2f mm\n", lowest[0], lowest[1]);
}
