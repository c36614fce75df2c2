// Next-best views (engine/observe/next_views.hpp, robot/view_candidates.hpp, robot/sim/auto_views.hpp): the
// candidate sweeps are the plan's sweep turned and rolled; on an upright T-profile, whose flange
// hides the space under it from the fixed plan, the views chosen carve under the flange, within
// the budget of views and arm seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/camera.hpp"
#include "eval/evaluate.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/core/raycast.hpp"
#include "engine/observe/surface_evidence.hpp"
#include "robot/sim/auto_views.hpp"
#include "robot/sim/object_set.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/view_candidates.hpp"

using namespace beamgrasp;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The plane a sweep frame's light lies in (world), from the capture's laser fixed in the camera.
Eigen::Vector3d light_normal(const Pose& camera_from_world, const Eigen::Vector3d& normal_in_camera) {
  return rotate_vector(rigid_inverse(camera_from_world), normal_in_camera);
}

// Fraction of a grid of points in the box [lo, hi] that the closed mesh holds.
double filled_share(const TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  RayScene scene;
  scene.add_mesh(mesh, 0);
  scene.commit();
  int in = 0, all = 0;
  for (double x = lo.x(); x <= hi.x(); x += 1.0)
    for (double y = lo.y(); y <= hi.y(); y += 1.0)
      for (double z = lo.z(); z <= hi.z(); z += 1.0, ++all) in += scene.inside(Eigen::Vector3d(x, y, z));
  return double(in) / all;
}

// The T-profile standing on its web (flat pose, seed 1), captured by the fixed plan on the rig at
// render seed 1.
struct UprightTProfile {
  sim::SimObject object = sim::sim_object("t-profile");
  Pose world_from_object = sim::object_pose(object.mesh, sim::PoseKind::Flat, 1);
  sim::SimRigSettings rig;
  sim::SimCapture capture;
};
UprightTProfile upright_t_profile() {
  UprightTProfile t;
  t.rig.render.seed = 1;
  t.rig.robot_from_world = sim::default_robot_from_world();
  t.capture = sim::simulate_capture(t.object.mesh, t.world_from_object, t.rig);
  return t;
}

}  // namespace

TEST(ViewCandidates, TheUnturnedSweepIsThePlansOwnAndRollingTiltsTheLightNotTheSheet) {
  const robot::AcquisitionPlan plan;
  const Eigen::Vector3d centre(3, -2, 0);
  const std::vector<Pose> own = robot::turned_sweep(plan, centre, 20, 0, 0);
  ASSERT_EQ(own.size(), 41u);
  for (size_t i = 0; i < own.size(); ++i)
    EXPECT_LT((own[i] - robot::laser_scan_pose(plan, centre.x() - 20 + double(i), centre.y())).norm(), 1e-9);
  // The simulated rig's light plane is world Y-Z at the stripe: its normal in the camera frame.
  const Eigen::Vector3d n_c = rotate_vector(own[0], Eigen::Vector3d::UnitX());
  // Turned by 90 degrees: the sheet is world X-Z and the frames advance along +y.
  const std::vector<Pose> turned = robot::turned_sweep(plan, centre, 20, 90, 0);
  EXPECT_NEAR(std::abs(light_normal(turned[0], n_c).y()), 1.0, 1e-9);
  EXPECT_NEAR(camera_centre(turned.back()).y() - camera_centre(turned.front()).y(), 40.0, 1e-9);
  // Rolled by 40 degrees about the sweep's line: the sheet keeps its normal (along x), and the
  // camera leaves the vertical plane of the stripe's line by the roll.
  const std::vector<Pose> rolled = robot::turned_sweep(plan, centre, 20, 0, 40);
  EXPECT_NEAR(std::abs(light_normal(rolled[0], n_c).x()), 1.0, 1e-9);
  const Eigen::Vector3d eye = camera_centre(rolled[0]) - Eigen::Vector3d(0, centre.y(), 0);
  EXPECT_NEAR(std::atan2(-eye.y(), eye.z()), 40 * kDeg, 1e-9);
}

TEST(NextViews, AutoCarvesUnderTheTProfilesFlangeWithinTheBudget) {
  UprightTProfile t = upright_t_profile();
  const sim::SimObject& object = t.object;
  const Pose& world_from_object = t.world_from_object;
  const sim::SimRigSettings& rig = t.rig;
  sim::SimCapture& capture = t.capture;
  const TriangleMesh truth = transformed(object.mesh, world_from_object);

  const ModelResult fixed = build_model(capture.capture, {});
  const sim::AutoViewReport report = sim::add_next_best_views(capture, object.mesh, world_from_object, rig);
  const ModelResult with_auto = build_model(capture.capture, {});

  // The budget: at most 6 extra views or sweeps and 10 s of arm motion, and what was added is in
  // the capture as ordinary views (with their true masks) and laser frames.
  ASSERT_FALSE(report.choice.chosen.empty());
  EXPECT_LE(report.choice.chosen.size(), 6u);
  EXPECT_LE(report.choice.plan.motion_s, 10.0);
  EXPECT_GT(report.choice.plan.motion_s, 0.0);
  EXPECT_EQ(capture.capture.views.size(), 9 + report.views_added);
  EXPECT_EQ(capture.true_masks.size(), capture.capture.views.size());

  // Under the flange, beside the web (the flange spans |x| <= 20 over 24 < z < 30, the web |x| <= 3,
  // both |y| <= 20 in object coordinates; flat, object and world axes agree).
  const Eigen::Vector3d shift = world_from_object.topRightCorner<3, 1>();
  const Eigen::Vector3d lo = shift + Eigen::Vector3d(6, -17, 2), hi = shift + Eigen::Vector3d(17, 17, 20);
  const Eigen::Vector3d lo2 = shift + Eigen::Vector3d(-17, -17, 2), hi2 = shift + Eigen::Vector3d(-6, 17, 20);
  const double under_fixed = 0.5 * (filled_share(fixed.mesh, lo, hi) + filled_share(fixed.mesh, lo2, hi2));
  const double under_auto = 0.5 * (filled_share(with_auto.mesh, lo, hi) + filled_share(with_auto.mesh, lo2, hi2));
  EXPECT_GT(under_fixed, 0.25) << "the fixed plan should leave much of the space under the flange";
  std::printf("under the flange: fixed %.3f, auto %.3f\n", under_fixed, under_auto);
  EXPECT_LT(under_auto, 0.6 * under_fixed) << "fixed " << under_fixed << ", auto " << under_auto;

  const double iou_fixed = evaluate_model(fixed.beams, fixed.combined, fixed.mesh, truth).iou;
  const double iou_auto = evaluate_model(with_auto.beams, with_auto.combined, with_auto.mesh, truth).iou;
  EXPECT_GT(iou_auto, iou_fixed + 0.1) << "fixed " << iou_fixed << ", auto " << iou_auto;
  // Nothing true is carved by the extra views.
  EXPECT_LT(evaluate_model(with_auto.beams, with_auto.combined, with_auto.mesh, truth).missed_fraction, 0.03);
}

// The flat nut's grasp closes on two opposite vertical faces, which the fixed plan's sweep lights at
// grazing incidence only. The choice gives each pad a short sweep rolled towards it, first and
// within the budget, and the grasp planned with them rests on laser-observed surface.
TEST(NextViews, EachPadOfTheBestGraspGetsASweepThatLightsIt) {
  const TriangleMesh nut = sim::make_hex_nut();
  const Pose world_from_object = sim::object_pose(nut, sim::PoseKind::Flat, 1);
  sim::SimRigSettings rig;
  rig.render.seed = 1;
  rig.robot_from_world = sim::default_robot_from_world();
  sim::SimCapture capture = sim::simulate_capture(nut, world_from_object, rig);
  auto smaller_pad_share = [](const Capture& c) {
    const ModelResult m = build_model(c, {});
    PlanSettings ps;
    EvidenceSettings es;
    es.beam_size = m.beams.beam_size;
    const SurfaceEvidence ev = surface_evidence(m.mesh, c, m.silhouettes, m.laser, es);
    ps.observed_weight = robot::ExtraViewSettings{}.observed_weight;  // as the cycle re-plans
    const PlanResult plan = plan_grasp(m.mesh, Gripper{}, ps, laser_observed(ev));
    if (plan.grasps.empty()) return -1.0;
    const auto pads = grasp_evidence(plan.surface, surface_evidence(plan.surface, c, m.silhouettes, m.laser, es),
                                     {plan.grasps.front()}, Gripper{}).front();
    return std::min(pads[0].laser, pads[1].laser);
  };
  const double fixed = smaller_pad_share(capture.capture);
  const sim::AutoViewReport report = sim::add_next_best_views(capture, nut, world_from_object, rig);
  const double with_auto = smaller_pad_share(capture.capture);
  std::printf("smaller pad laser share: fixed %.2f, auto %.2f (%zu extras, %.1f s)\n", fixed, with_auto,
              report.choice.chosen.size(), report.choice.plan.motion_s);
  EXPECT_LT(fixed, 0.5) << "the fixed plan should leave a pad on silhouette-bounded surface";
  ASSERT_GE(report.choice.plan.chosen.size(), 2u);
  for (int side = 0; side < 2; ++side) {
    const ChosenView& c = report.choice.plan.chosen[size_t(side)];
    EXPECT_EQ(c.for_pad, side);
    EXPECT_EQ(report.choice.reachable[c.candidate].kind, ViewCandidate::Kind::LaserSweep);
  }
  EXPECT_LE(report.choice.plan.chosen.size(), 6u);
  EXPECT_LE(report.choice.plan.motion_s, 10.0);
  EXPECT_GE(with_auto, 0.5);
}

// The volumetric gain (NextViewGain::Volume) on the upright T-profile: what it counts is the
// unobserved volume as model.json reports it; a view that repeats a capture view's lines expects
// nothing; a low view along the flange expects the space under it; and the view from the opposite
// side looks along the same lines, so once one is taken the other expects little.
TEST(NextViews, TheVolumetricGainCountsOnlyNewLinesClearOfObservedSurface) {
  const UprightTProfile t = upright_t_profile();
  const sim::SimRigSettings& rig = t.rig;
  const Capture& c = t.capture.capture;
  const ModelResult m = build_model(c, {});
  EvidenceSettings es;
  es.beam_size = m.beams.beam_size;
  const SurfaceEvidence ev = surface_evidence(m.mesh, c, m.silhouettes, m.laser, es);

  const Eigen::Vector3d centre = 0.5 * (c.workspace.min + c.workspace.max);
  std::vector<ViewCandidate> candidates;
  ViewCandidate own;
  own.name = "capture view 1";
  own.poses = {c.views[1].camera_from_world};
  candidates.push_back(own);
  for (const ViewCandidate& v : robot::candidate_views(rig.plan, centre, 30.0))
    if (v.name == "view elevation 10 azimuth 90 range 300" || v.name == "view elevation 10 azimuth -90 range 300")
      candidates.push_back(v);
  ASSERT_EQ(candidates.size(), 3u);

  NextViewSettings s;
  s.gain = NextViewGain::Volume;
  s.evidence = es;
  const NextViewPlan plan = choose_next_views(m.mesh, ev, c, m.silhouettes, {}, candidates, s);
  EXPECT_EQ(plan.gain, NextViewGain::Volume);
  EXPECT_NEAR(plan.unobserved_area, unobserved_volume(m.mesh, ev, s.evidence.beam_size).unobserved_mm3, 1e-6);
  ASSERT_EQ(plan.first_gains.size(), 3u);
  std::printf("unobserved %.0f mm^3; expected: own view %.0f, el 10 az 90 %.0f, az -90 %.0f mm^3\n",
              plan.unobserved_area, plan.first_gains[0], plan.first_gains[1], plan.first_gains[2]);
  EXPECT_EQ(plan.first_gains[0], 0.0);
  for (int k = 1; k <= 2; ++k) EXPECT_GT(plan.first_gains[size_t(k)], 0.3 * plan.unobserved_area);
  ASSERT_EQ(plan.chosen.size(), 1u) << "the opposite view repeats the first's lines";
  EXPECT_NE(plan.chosen[0].candidate, 0u);
  EXPECT_EQ(plan.stopped, "gain under threshold");
}
