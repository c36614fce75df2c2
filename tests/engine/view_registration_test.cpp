// Registering the views to each other (engine/model/view_registration.hpp), on rendered scenes whose
// poses are then disturbed the way a hand-eye error and the arm's per-move errors disturb them.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "eval/evaluate.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/model/view_registration.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/capture_renderer.hpp"

namespace beamgrasp {
namespace {

struct Scene {
  sim::SimCapture sim;
  TriangleMesh truth;  // in the world
};

Scene rendered(const TriangleMesh& object, sim::PoseKind kind, unsigned seed) {
  sim::SimRigSettings rig;
  const Pose world_from_object = sim::object_pose(object, kind, seed);
  Scene s{sim::simulate_capture(object, world_from_object, rig), transformed(object, world_from_object)};
  return s;
}

// Every view and laser frame moved by `common` in the camera frame, each view also by its own
// seeded shift of up to `own` mm per axis: what a hand-eye error and the arm's errors do.
Capture disturbed(const Capture& c, const Eigen::Vector2d& common, double own, unsigned seed) {
  Capture d = c;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-own, own);
  for (View& v : d.views) v.camera_from_world = shifted_in_camera(v.camera_from_world, common + Eigen::Vector2d(u(rng), u(rng)));
  if (d.laser)
    for (View& f : d.laser->frames) f.camera_from_world = shifted_in_camera(f.camera_from_world, common);
  return d;
}

double iou_of(const ModelResult& r, const TriangleMesh& truth) {
  return evaluate_model(r.beams, r.combined, r.mesh, truth).iou;
}

ModelSettings registering() {
  ModelSettings s;
  s.registration.enabled = true;
  return s;
}

}  // namespace

TEST(ViewRegistration, FindsTheCommonShiftAndGivesBackTheModelASmallPartLoses) {
  // A 12 mm cube: a 1.5 mm misregistration is an eighth of its width, carved from every side.
  const Scene s = rendered(sim::make_box(12, 12, 12), sim::PoseKind::Flat, 1);
  const double clean = iou_of(build_model(s.sim.capture, {}), s.truth);
  const Eigen::Vector2d common(1.5, -1.0);
  const Capture bad = disturbed(s.sim.capture, common, 0.3, 7);
  const double unregistered = iou_of(build_model(bad, {}), s.truth);
  const ModelResult r = build_model(bad, registering());
  ASSERT_TRUE(r.registration);
  const double registered = iou_of(r, s.truth);
  std::printf("IoU clean %.3f, disturbed %.3f, registered %.3f; common shift found (%.2f, %.2f) mm for (%.2f, %.2f), "
              "incoherence %.2f -> %.2f px, volume %.0f -> %.0f mm^3, %.0f ms\n",
              clean, unregistered, registered, r.registration->common_mm.x(), r.registration->common_mm.y(),
              -common.x(), -common.y(), r.registration->incoherence_before_px, r.registration->incoherence_after_px,
              r.registration->volume_before_mm3, r.registration->volume_after_mm3, r.registration->ms);
  EXPECT_LT(unregistered, clean - 0.2) << "the disturbance should cost the cube much of its model";
  EXPECT_GT(registered, clean - 0.08);
  // Not all of it is seen: with every view moved alike, part of the shift is a move of the whole
  // scene (the side views' vertical shift is the object standing higher), which carves nothing.
  EXPECT_LT((r.registration->common_mm + common).norm(), 0.5 * common.norm());
  EXPECT_TRUE(r.registration->accepted);
  EXPECT_LT(r.registration->incoherence_after_px, r.registration->incoherence_before_px);
  EXPECT_GT(r.registration->volume_after_mm3, r.registration->volume_before_mm3);
}

TEST(ViewRegistration, LeavesRegisteredViewsAlmostWhereTheyAre) {
  // Exact poses: the search may not walk away from them (and the model not lose by it).
  const Scene s = rendered(sim::make_box(30, 20, 15), sim::PoseKind::Random, 2);
  const ModelResult plain = build_model(s.sim.capture, {});
  const ModelResult r = build_model(s.sim.capture, registering());
  ASSERT_TRUE(r.registration);
  std::printf("accepted %d: incoherence %.2f -> %.2f px, volume %.0f -> %.0f mm^3, common (%.2f, %.2f) mm\n",
              r.registration->accepted, r.registration->incoherence_before_px, r.registration->incoherence_after_px,
              r.registration->volume_before_mm3, r.registration->volume_after_mm3, r.registration->common_mm.x(),
              r.registration->common_mm.y());
  EXPECT_LT(r.registration->common_mm.norm(), 0.3);
  for (size_t i = 0; i < r.registration->view_mm.size(); ++i)
    EXPECT_LT(r.registration->view_mm[i].norm(), 0.5) << "view " << i;
  EXPECT_GT(iou_of(r, s.truth), iou_of(plain, s.truth) - 0.02);
}

TEST(ViewRegistration, OffByDefaultAndTheCaptureIsNotChanged) {
  const Scene s = rendered(sim::make_box(20, 20, 10), sim::PoseKind::Flat, 3);
  const ModelResult plain = build_model(s.sim.capture, {});
  EXPECT_FALSE(plain.registration);
  Capture c = disturbed(s.sim.capture, {1.0, 1.0}, 0.0, 1);
  const Pose before = c.views[3].camera_from_world;
  const ModelResult r = build_model(c, registering());
  EXPECT_TRUE((c.views[3].camera_from_world - before).isZero(0));  // build_model registers a copy
  ASSERT_TRUE(r.registration);
  // apply_registration moves the views and frames as reported.
  Capture applied = c;
  apply_registration(applied, *r.registration);
  const Eigen::Vector2d moved = (applied.views[3].camera_from_world - before).block<2, 1>(0, 3);
  EXPECT_NEAR((moved - r.registration->common_mm - r.registration->view_mm[3]).norm(), 0.0, 1e-9);
  ASSERT_TRUE(applied.laser);
  const Eigen::Vector2d frame_moved =
      (applied.laser->frames[0].camera_from_world - c.laser->frames[0].camera_from_world).block<2, 1>(0, 3);
  EXPECT_NEAR((frame_moved - r.registration->laser_mm).norm(), 0.0, 1e-9);
}

// The cycle's --register-views auto (robot/cycle/run_cycle.hpp): views that agree as given are
// refused without a search and carved as unregistered views are, grown by the margin; views that
// disagree by more are registered and carved as found.
TEST(ViewRegistration, OnlyViewsThatDisagreeAreRegisteredAndTheRestKeepTheirMargin) {
  const Scene s = rendered(sim::make_box(12, 12, 12), sim::PoseKind::Flat, 1);
  const Capture bad = disturbed(s.sim.capture, {1.5, -1.0}, 0.3, 7);
  ModelSettings gated = registering();
  gated.silhouettes.margin_px = 0;
  gated.registration.refused_margin_px = 2;
  const ModelResult always = build_model(bad, gated);
  ASSERT_TRUE(always.registration && always.registration->accepted);
  const double disagreement = always.registration->incoherence_before_px;

  gated.registration.min_incoherence_px = disagreement - 0.01;
  const ModelResult searched = build_model(bad, gated);
  ASSERT_TRUE(searched.registration);
  EXPECT_TRUE(searched.registration->accepted);
  EXPECT_EQ(searched.registration->common_mm, always.registration->common_mm);

  gated.registration.min_incoherence_px = disagreement + 0.01;
  const ModelResult refused = build_model(bad, gated);
  ASSERT_TRUE(refused.registration);
  EXPECT_FALSE(refused.registration->accepted);
  EXPECT_EQ(refused.registration->incoherence_before_px, disagreement);
  EXPECT_EQ(refused.registration->incoherence_after_px, disagreement);
  EXPECT_TRUE(refused.registration->common_mm.isZero(0));
  ModelSettings grown;
  grown.silhouettes.margin_px = 2;
  const ModelResult unregistered = build_model(bad, grown);
  EXPECT_EQ(refused.mesh.vertices, unregistered.mesh.vertices) << "carved as the unregistered views, 2 px grown";
  EXPECT_EQ(refused.mesh.triangles, unregistered.mesh.triangles);
  ModelSettings as_found;
  const ModelResult bare = build_model(bad, as_found);
  EXPECT_NE(refused.mesh.vertices, bare.mesh.vertices) << "the margin must make a difference here";
  std::printf("incoherence as given %.2f px; registered IoU %.3f, refused (2 px margin) %.3f\n", disagreement,
              iou_of(always, s.truth), iou_of(refused, s.truth));
}

}  // namespace beamgrasp
