// One model and one plan on a bundled capture, for the sanitizer build (scripts/sanitize.sh): the
// whole of steps 3-7 (silhouettes, carve, laser, combine, mesh, patches, pairs, checks) runs under
// AddressSanitizer and UndefinedBehaviorSanitizer, and the grasp must still be the nut's 30 mm.
#include <gtest/gtest.h>

#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "io/capture_io.hpp"

using namespace beamgrasp;

TEST(SanitizedPipeline, ModelsAndPlansTheBundledHexNut) {
  const Capture capture = io::read_capture(std::string(BEAMGRASP_SOURCE_DIR) + "/datasets/hexnut-flat");
  ModelStream stream(capture, ModelSettings{});
  for (size_t i = 0; i < capture.views.size(); ++i) stream.add_view(i, capture.views[i]);
  for (size_t i = 0; i < capture.laser->frames.size(); ++i) stream.add_laser_frame(i, capture.laser->frames[i]);
  const ModelResult model = stream.finish();
  ASSERT_GT(model.combined.non_empty(), 100);
  ASSERT_FALSE(model.mesh.triangles.empty());
  const PlanResult plan = plan_grasp(model.mesh, Gripper{}, PlanSettings{});
  ASSERT_FALSE(plan.grasps.empty()) << plan.reason;
  EXPECT_NEAR(plan.grasps.front().width, 30.0, 2.5);
}
