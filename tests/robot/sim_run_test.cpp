// One simulated cycle as `run` and `eval` run it: the verdict and its stages; two cycles on two
// threads give what each gives alone (eval's results do not depend on --jobs).
#include <algorithm>
#include <thread>

#include <gtest/gtest.h>

#include <cstdio>

#include "robot/sim/object_meshes.hpp"
#include "robot/runs/sim_run.hpp"

namespace beamgrasp {
namespace {

sim::SimRunSpec spec_for(const std::string& object, sim::PoseKind pose, unsigned seed, double level) {
  sim::SimRunSpec s;
  s.object = sim::sim_object(object);
  s.pose = pose;
  s.seed = seed;
  s.errors = sim::errors_at_level(level);
  s.calibration = sim::rig_as_built(sim::default_arm(), true, 1).as_calibration();
  s.physics = false;
  return s;
}

std::string events(const robot::CycleLog& log) {
  std::string e;
  for (const auto& x : log.events) e += "  " + x + "\n";
  return e;
}

TEST(SimRun, TwoCyclesOnTwoThreadsGiveWhatEachGivesAlone) {
  const sim::SimRunSpec a = spec_for("hexnut", sim::PoseKind::Flat, 1, 1.0);
  const sim::SimRunSpec b = spec_for("hexnut", sim::PoseKind::Flat, 2, 1.0);
  robot::CycleLog la, lb, la2, lb2;
  const sim::SimRunOutcome alone_a = sim::run_sim_cycle(a, la);
  const sim::SimRunOutcome alone_b = sim::run_sim_cycle(b, lb);
  sim::SimRunOutcome together_a, together_b;
  std::thread ta([&] { together_a = sim::run_sim_cycle(a, la2); });
  std::thread tb([&] { together_b = sim::run_sim_cycle(b, lb2); });
  ta.join();
  tb.join();
  EXPECT_EQ(alone_a.success, together_a.success) << events(la) << "---\n" << events(la2);
  EXPECT_EQ(alone_b.success, together_b.success) << events(lb) << "---\n" << events(lb2);
  EXPECT_EQ(alone_a.failure_reason, together_a.failure_reason);
  EXPECT_EQ(alone_a.planned_width, together_a.planned_width);
  EXPECT_EQ(alone_b.planned_width, together_b.planned_width);
  EXPECT_EQ(alone_a.motion_s, together_a.motion_s);
  EXPECT_TRUE(alone_a.success) << beamgrasp::robot::run_stage_name(alone_a.failure_stage) << ": " << alone_a.failure_reason << "\n" << events(la);
}

// --views auto in the cycle: after the fixed plan's model the arm takes the next-best views and
// sweeps (each a stage of its own, within the budget), the model is built again with them (more
// views and laser frames in the capture), and the pick still holds.
TEST(SimRun, TheCycleLooksAgainUnderTheTProfilesFlangeAndStillPicks) {
  sim::SimRunSpec spec = spec_for("t-profile", sim::PoseKind::Flat, 2, 1.0);
  spec.look.enabled = true;
  robot::CycleLog log;
  const sim::SimRunOutcome o = sim::run_sim_cycle(spec, log);
  ASSERT_TRUE(o.result.extra_views.has_value()) << events(log);
  const robot::ExtraViewChoice& x = *o.result.extra_views;
  ASSERT_FALSE(x.chosen.empty()) << events(log);
  EXPECT_LE(x.chosen.size(), 6u);
  EXPECT_LE(x.plan.motion_s, 10.0);
  size_t views = 0, sweeps = 0;
  for (const ViewCandidate& v : x.chosen) (v.kind == ViewCandidate::Kind::Silhouette ? views : sweeps)++;
  const Capture& c = o.result.acquisition.capture;
  EXPECT_EQ(c.views.size(), 9 + views);
  EXPECT_EQ(o.result.acquisition.true_masks.size(), c.views.size());
  bool took = false, remodelled = false;
  for (const auto& st : log.stages) {
    took |= st.name == "extra views";
    remodelled |= st.name == "model (with extra views)";
  }
  EXPECT_TRUE(took && remodelled) << events(log);
  if (sweeps > 0) {
    EXPECT_GT(c.laser->frames.size(), 70u);
  }
  EXPECT_TRUE(o.success) << beamgrasp::robot::run_stage_name(o.failure_stage) << ": " << o.failure_reason << "\n" << events(log);
}

// Thin parts lying flat (household set, robot/sim/household_set.hpp): the wrench's 6 mm bar and
// the scissors' 5 mm blades meet the pads with an edge a few millimetres high. Closing axes only
// every 10 degrees met the wrench lying at 57 degrees, and the scissors' tapered blades, at one end
// of the pad: no grasp. The footprint's own axes and the jaws turned onto the faces pick both; the
// long wrench off the table's centre also had the far end of its laser sweep out of reach.
TEST(SimRun, ThinPartsLyingFlatArePickedAcrossTheirWidthFromAbove) {
  struct Case {
    const char* object;
    sim::PoseKind pose;
    unsigned seed;
  };
  for (const Case c : {Case{"wrench", sim::PoseKind::Random, 3}, Case{"scissors", sim::PoseKind::Flat, 6},
                       Case{"wrench", sim::PoseKind::Random, 1}}) {
    robot::CycleLog log;
    const sim::SimRunOutcome o = sim::run_sim_cycle(spec_for(c.object, c.pose, c.seed, 1.0), log);
    const std::string where = std::string(c.object) + " seed " + std::to_string(c.seed);
    if (c.seed == 1) EXPECT_NE(events(log).find("without the"), std::string::npos) << "the sweep as planned\n" << events(log);
    EXPECT_TRUE(o.success) << where << ": " << robot::run_stage_name(o.failure_stage) << ": " << o.failure_reason
                           << "\n" << events(log);
    if (!o.success) continue;
    const Grasp& g = o.result.grasp_at(o.result.pick.rank);
    // Across the part's width, from above, the tips over the table but below the part's top.
    const Eigen::Vector3d approach = g.world_from_tool.block<3, 1>(0, 2);
    EXPECT_LT(approach.z(), -0.95) << where;
    EXPECT_GE(g.world_from_tool(2, 3), 1.0 - 1e-9) << where;  // the table clearance
    EXPECT_LT(g.world_from_tool(2, 3), 8.6) << where;
    ASSERT_TRUE(o.width_check.has_value()) << where;
    EXPECT_GE(o.width_check->true_width, o.width_check->low) << where;
    EXPECT_LE(o.width_check->true_width, o.width_check->high) << where;
  }
}

}  // namespace
}  // namespace beamgrasp

namespace beamgrasp {

// A hand-eye error is fixed in the camera frame: at three times a real arm's errors the views'
// silhouettes stand a few pixels apart and carve a 10 mm cube down to a sliver, on which no grasp is
// found. Registering the views to each other first (engine/model/view_registration.hpp) gives it back.
TEST(SimRun, RegisteringTheViewsGivesASmallCubeBackItsModelAtThreeTimesARealArmsErrors) {
  sim::SimRunSpec s;
  s.object.name = "cube10";
  s.object.mesh = sim::make_box(10, 10, 10);
  s.object.parts = {s.object.mesh.vertices};  // one convex part: its corners
  s.pose = sim::PoseKind::Flat;
  s.seed = 3;
  s.errors = sim::errors_at_level(3.0);
  s.calibration = sim::rig_as_built(sim::default_arm(), true, 1).as_calibration();
  s.physics = false;
  s.model.register_views = robot::RegisterViews::Off;
  robot::CycleLog off_log, on_log;
  const sim::SimRunOutcome off = sim::run_sim_cycle(s, off_log);
  s.model.register_views = robot::RegisterViews::On;
  const sim::SimRunOutcome on = sim::run_sim_cycle(s, on_log);
  ASSERT_TRUE(off.accuracy && on.accuracy);
  ASSERT_TRUE(on.result.model && on.result.model->registration);
  const ViewRegistration& r = *on.result.model->registration;
  std::printf("IoU %.3f -> %.3f; held %d -> %d; incoherence %.2f -> %.2f px, common (%.2f, %.2f) mm, %.0f ms\n",
              off.accuracy->iou, on.accuracy->iou, off.success, on.success, r.incoherence_before_px,
              r.incoherence_after_px, r.common_mm.x(), r.common_mm.y(), r.ms);
  EXPECT_LT(off.accuracy->iou, 0.4) << "the errors should carve the cube away";
  EXPECT_TRUE(r.accepted);
  EXPECT_GT(on.accuracy->iou, off.accuracy->iou + 0.25);
  EXPECT_TRUE(on.success) << beamgrasp::robot::run_stage_name(on.failure_stage) << ": " << on.failure_reason;
}

}  // namespace beamgrasp

namespace beamgrasp {

// The pads seated past the closing line (PlanSettings::pad_seat), the whole cycle at a real arm's
// errors and judged by the physics: a 30 mm ball cut flat 2 mm up. The arm's errors tilt the planned
// closing axis and lift its line off the equator, where the pads' tip edges, on the paper's tip,
// squeeze the ball out of the jaws in the lift; seated, their faces hold it.
TEST(SimRun, ABallIsHeldOnThePadsFacesNotSqueezedOutByTheirTipEdges) {
  sim::SimRunSpec s;
  s.object.name = "cut-ball";
  s.object.mesh = sim::make_sphere(15.0, Eigen::Vector3d(0, 0, 15.0), 3);
  for (Eigen::Vector3d& v : s.object.mesh.vertices) v.z() = std::max(v.z(), 2.0) - 2.0;
  s.object.parts = {s.object.mesh.vertices};  // convex: one part
  s.pose = sim::PoseKind::Flat;
  s.seed = 6;  // measured: seeds 2 and 6 drop the ball unseated, seed 1 holds it either way
  s.errors = sim::errors_at_level(1.0);
  s.calibration = sim::rig_as_built(sim::default_arm(), true, 1).as_calibration();
  s.physics = true;
  robot::CycleLog seated_log, edge_log;
  const sim::SimRunOutcome seated = sim::run_sim_cycle(s, seated_log);
  s.pad_seat = 0;
  const sim::SimRunOutcome on_edges = sim::run_sim_cycle(s, edge_log);
  std::printf("seed %u seated: %s / %s; tip on the line: %s / %s\n", s.seed, seated.success ? "held" : "not held",
              seated.physics_detail.c_str(), on_edges.success ? "held" : "not held",
              on_edges.physics_detail.c_str());
  EXPECT_TRUE(seated.success) << beamgrasp::robot::run_stage_name(seated.failure_stage) << ": " << seated.failure_reason << "\n" << events(seated_log);
  EXPECT_FALSE(on_edges.success) << events(edge_log);
}

}  // namespace beamgrasp
