// Several objects on the table: the layout (in the disc, apart or touching, settled), the model
// of a rendered scene separated into its objects (each against its true mesh), and grasps planned
// on each clear of its neighbours.
#include <algorithm>
#include <cstdio>
#include <optional>

#include <gtest/gtest.h>

#include "engine/core/raycast.hpp"
#include "engine/laser/laser.hpp"
#include "engine/laser/stripe_reach.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/scene/plan_scene.hpp"
#include "engine/scene/view_support.hpp"
#include "eval/evaluate.hpp"
#include "robot/cycle/aimed_sweeps.hpp"
#include "robot/sim/capture_renderer.hpp"
#include "robot/sim/household_set.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/object_set.hpp"
#include "robot/runs/scene_run.hpp"
#include "robot/sim/scene_layout.hpp"
#include "robot/sim/workcell.hpp"

namespace beamgrasp {
namespace {

std::vector<sim::SimObject> objects_named(const std::vector<std::string>& names) {
  std::vector<sim::SimObject> out;
  for (const auto& n : names) out.push_back(sim::sim_object(n));
  return out;
}

TEST(SceneLayout, ObjectsRestInTheDiscApartOrTouchingAndAQuarterOfScenesTouch) {
  const sim::SceneLayoutSettings s;
  int touching = 0, scenes = 0;
  for (unsigned seed = 1; seed <= 24; ++seed) {
    const auto placed = sim::lay_out_scene(objects_named({"box", "cylinder", "hexnut"}), seed, s);
    ASSERT_EQ(placed.size(), 3u);
    bool touch = false;
    for (size_t a = 0; a < placed.size(); ++a) {
      const TriangleMesh m = transformed(placed[a].object.mesh, placed[a].world_from_object);
      Eigen::Vector3d lo, hi;
      mesh_bounds(m, lo, hi);
      EXPECT_NEAR(lo.z(), 0.0, 0.6) << "seed " << seed << ": settled on the table";
      for (const auto& v : m.vertices) EXPECT_LE((v.head<2>() - s.centre).norm(), s.disc_mm / 2 + 2.0) << "seed " << seed;
      for (size_t b = a + 1; b < placed.size(); ++b) {
        const double gap = sim::footprint_gap(placed[a], placed[b]);
        if (gap < 1.0) touch = true;
        else EXPECT_GE(gap, s.min_gap_mm - 1.0) << "seed " << seed;
      }
    }
    touching += touch;
    ++scenes;
  }
  EXPECT_GE(touching * 4, scenes) << touching << " of " << scenes << " scenes touch";
}

// A rendered scene's capture: the layout's objects as one mesh, the widened plan.
sim::SimCapture render_scene(const std::vector<sim::PlacedObject>& placed, unsigned seed) {
  sim::SimRigSettings rs;
  rs.plan = robot::widened_for_scene(rs.plan, 160.0, Eigen::Vector2d(60, 0));
  rs.render.seed = seed;
  return sim::simulate_capture(sim::scene_mesh(placed), Pose::Identity(), rs);
}

// The scene model's objects against the truth: each true object matched by the modelled one it
// overlaps most, with that IoU.
struct Match {
  int modelled = -1;
  double iou = 0;
};
std::vector<Match> match_objects(const std::vector<sim::PlacedObject>& placed, const ScenePlan& plan) {
  std::vector<Match> out;
  for (const sim::PlacedObject& p : placed) {
    const TriangleMesh truth = transformed(p.object.mesh, p.world_from_object);
    Match m;
    for (size_t k = 0; k < plan.objects.size(); ++k) {
      const double iou = solid_iou(plan.objects[k].mesh, truth, 1.0);
      if (iou > m.iou) m = {int(k), iou};
    }
    out.push_back(m);
  }
  return out;
}

sim::PlacedObject flat_at(const std::string& name, double x, double y, double yaw_deg = 0) {
  sim::PlacedObject p;
  p.object = sim::sim_object(name);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw_deg * 3.14159265358979 / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.world_from_object = make_pose(r, Eigen::Vector3d(x, y, 0));
  return p;
}

// Models and plans the rendered scene; checks every true object is found once, confirmed and like
// its truth, and that every grasp planned keeps the fingers clear of the other true objects. With
// `split`: whether every object was split from a part it touched.
void expect_objects_found(const std::vector<sim::PlacedObject>& placed, unsigned seed, double min_iou,
                          std::optional<bool> split = {}) {
  const sim::SimCapture sc = render_scene(placed, seed);
  Capture capture = sc.capture;
  prepare_scene_capture(capture);
  const ModelResult model = build_model(capture, ModelSettings{});
  PlanSettings ps;
  ps.top_k = 5;
  const ScenePlan plan = plan_scene(model, Gripper{}, ps);
  for (const SceneObject& o : plan.objects)
    std::printf("object: volume %.0f, laser %d, %s, bounds (%.1f %.1f %.1f)-(%.1f %.1f %.1f)\n", o.volume_mm3,
                o.laser_points, object_status_name(o.status), o.lo.x(), o.lo.y(), o.lo.z(), o.hi.x(), o.hi.y(), o.hi.z());
  ASSERT_EQ(plan.objects.size(), placed.size()) << "modelled objects";
  if (split)
    for (const SceneObject& o : plan.objects) EXPECT_EQ(o.split_from_neighbour, *split) << o.evidence;
  const std::vector<Match> found = match_objects(placed, plan);
  std::vector<int> seen;
  for (size_t t = 0; t < placed.size(); ++t) {
    EXPECT_GE(found[t].iou, min_iou) << placed[t].object.name;
    ASSERT_GE(found[t].modelled, 0);
    EXPECT_EQ(plan.objects[size_t(found[t].modelled)].status, ObjectStatus::Confirmed) << placed[t].object.name;
    seen.push_back(found[t].modelled);
  }
  // Every object found is needed by some view (the phantom test, run here on all of them: the
  // plan runs it only on those the laser did not confirm).
  std::vector<const TriangleMesh*> meshes;
  for (const SceneObject& o : plan.objects) meshes.push_back(&o.mesh);
  const std::vector<ViewSupport> support = view_support(meshes, model.silhouettes, model.view_poses);
  for (size_t t = 0; t < placed.size(); ++t)
    EXPECT_GE(support[size_t(found[t].modelled)].views_needing, 1) << placed[t].object.name << ": no view needs it";
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::unique(seen.begin(), seen.end()), seen.end()) << "two true objects matched one modelled";
  EXPECT_FALSE(plan.ranked.empty()) << plan.reason;
  // The fingers of every grasp clear every true object other than the one it is planned on.
  for (size_t g = 0; g < plan.ranked.size(); ++g) {
    const int on = plan.ranked_object[g];
    for (size_t t = 0; t < placed.size(); ++t) {
      if (found[t].modelled == on) continue;
      const TriangleMesh other = transformed(placed[t].object.mesh, placed[t].world_from_object);
      EXPECT_FALSE(neighbour_in_the_way(plan.ranked[g], Neighbours{surface_samples(other, 2.0), 0.0}, Gripper{}, ps))
          << "grasp " << g << " on modelled object " << on << " meets " << placed[t].object.name;
    }
  }
}

TEST(SceneModel, TwoBoxesApartAreTwoConfirmedObjectsEachLikeItsTruth) {
  expect_objects_found({flat_at("tall-box", 20, 10), flat_at("box", 95, -20, 30)}, 3, 0.75);
}

// Two tall parts 25 mm apart: the circle views' cones cross over the gap, and the laser and the top
// view must leave no phantom there to plan on.
TEST(SceneModel, TallPartsWithAGapBetweenLeaveNoPhantomInIt) {
  expect_objects_found({flat_at("tall-box", 40, -28), flat_at("tall-box", 40, 28)}, 4, 0.75);
}

// The phantom test by the views (engine/scene/view_support.hpp) on the two tall parts' model:
// each part has pixels only it explains in most views. Volume added where every line of sight
// through it already meets a part, or meets nothing (a cube resting on the top of one part, a
// copy of a part's middle, a cube out on the empty table), is needed by no view; and the part
// whose middle was copied is needed all the same.
TEST(SceneModel, EveryViewNeedsARealPartAndNoViewNeedsVolumeItsNeighboursExplain) {
  const std::vector<sim::PlacedObject> placed = {flat_at("tall-box", 40, -28), flat_at("tall-box", 40, 28)};
  const sim::SimCapture sc = render_scene(placed, 4);
  Capture capture = sc.capture;
  prepare_scene_capture(capture);
  const ModelResult model = build_model(capture, ModelSettings{});
  ASSERT_EQ(model.view_poses.size(), model.silhouettes.size());
  const ScenePlan plan = plan_scene(model, Gripper{}, PlanSettings{});
  ASSERT_EQ(plan.objects.size(), 2u);
  const TriangleMesh& a = plan.objects[0].mesh;
  const TriangleMesh& b = plan.objects[1].mesh;
  const int views = int(model.silhouettes.size());
  for (const SceneObject& o : plan.objects) EXPECT_EQ(o.views_needing, -1) << "confirmed by the laser: not tested";
  Eigen::Vector3d lo, hi;
  mesh_bounds(a, lo, hi);
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  const TriangleMesh on_top = transformed(sim::make_box(8, 8, 6), make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(mid.x(), mid.y(), hi.z())));
  const TriangleMesh inside = transformed(sim::make_box(10, 10, 20), make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(mid.x(), mid.y(), 15)));
  const TriangleMesh on_table = transformed(sim::make_box(10, 10, 10), make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(110, 60, 0)));
  const std::vector<ViewSupport> s =
      view_support({&a, &b, &on_top, &inside, &on_table}, model.silhouettes, model.view_poses);
  for (size_t k = 0; k < s.size(); ++k) std::printf("object %zu: %d views need it (most sole pixels %ld)\n", k, s[k].views_needing, s[k].most_sole_px);
  EXPECT_GE(s[0].views_needing, views / 2) << "the part whose middle is copied";
  EXPECT_GE(s[1].views_needing, views / 2);
  EXPECT_EQ(s[2].views_needing, 0) << "a cube on a part's top";
  EXPECT_EQ(s[3].views_needing, 0) << "a copy of a part's middle";
  EXPECT_EQ(s[4].views_needing, 0) << "a cube on the empty table";
}

// Without a laser point on it, the one object on the table that the views need is planned on (as
// the single-object cycle plans); beside a neighbour, each stays ambiguous, planned around only.
TEST(SceneModel, AnObjectTheLaserMissedIsPlannedOnOnlyWhenItIsAloneAndTheViewsNeedIt) {
  for (const bool alone : {true, false}) {
    std::vector<sim::PlacedObject> placed = {flat_at("tall-box", 40, -28)};
    if (!alone) placed.push_back(flat_at("box", 60, 40, 20));
    const sim::SimCapture sc = render_scene(placed, 9);
    Capture capture = sc.capture;
    prepare_scene_capture(capture);
    const ModelResult model = build_model(capture, ModelSettings{});
    ModelResult missed = model;
    missed.laser = {};  // the sweep caught nothing
    const ScenePlan plan = plan_scene(missed, Gripper{}, PlanSettings{});
    ASSERT_EQ(plan.objects.size(), placed.size()) << (alone ? "alone" : "with a neighbour");
    for (const SceneObject& o : plan.objects) {
      std::printf("%s: %s, %d views: %s\n", alone ? "alone" : "beside another", object_status_name(o.status),
                  o.views_needing, o.evidence.c_str());
      EXPECT_GE(o.views_needing, 1);
      EXPECT_EQ(o.status, alone ? ObjectStatus::Confirmed : ObjectStatus::Ambiguous);
    }
    EXPECT_EQ(plan.ranked.empty(), !alone) << plan.reason;
  }
}

TEST(SceneModel, ATallPartBesideAFlatOneAreBothFound) {
  expect_objects_found({flat_at("tall-box", 30, 0), flat_at("plate", 95, 10, 90)}, 5, 0.6);
}

// Two parts that touch are one piece of the model; the top steps from 55 mm to 5 mm along a 30 mm
// contact that is a neck of the footprint (the plate is 50 mm wide there), so it is split in two.
// The plate's part keeps the hull's excess beside the box, where the box hides the plate from the
// circle views and the laser: 13,800 mm^3 against its 9,000 (16,300 while regions grew by small
// rises, which took part of that excess's ramp; modelled as one piece, the two matched one object
// and the plate's IoU was 0.004).
TEST(SceneModel, ATallBoxAgainstAPlateAreTwoObjects) {
  expect_objects_found({flat_at("tall-box", 30, 0), flat_at("plate", 61.5, 5, 90)}, 6, 0.5, true);
}

// The same pair turned 35 degrees: the contact runs across the beam grid as a staircase, whose
// cell edges add up to 1.39 times its length. Counted so, the contact was longer than the box's
// side, no neck, and the pair stayed one object.
TEST(SceneModel, ATallBoxAgainstAPlateTurnedAcrossTheGridAreTwoObjects) {
  expect_objects_found({flat_at("tall-box", 33.86, -8.24, 35), flat_at("plate", 56.80, 13.92, 125)}, 6, 0.5, true);
}

// A stepped part is not two: the bracket's top steps from its plate to its upright along the
// plate's whole width (no neck), and a star's footprint has necks everywhere at one height.
TEST(SceneModel, ABracketAndAStarStayOneObjectEach) {
  expect_objects_found({flat_at("bracket", 25, 0), flat_at("star", 100, -10)}, 7, 0.5, false);
}

// A gear's tooth against a ring, both 12 mm high (scene seed 8 of three objects): no step in the
// top, but the footprint narrows to the tooth between two parts 30 mm and more across. Modelled
// as one piece, every grasp closed on the pair and slipped.
TEST(SceneModel, AGearTouchingARingOfItsHeightAreTwoObjects) {
  expect_objects_found({flat_at("gear", -18.82, 9.09, 168.0), flat_at("ring", 11.30, 41.20)}, 8, 0.5, true);
}

// The clearing loop on a scene whose two parts touch (the layout slides one against the other):
// both are picked, one at a time, and delivered.
TEST(SceneRun, TwoPartsThatTouchAreClearedOneAtATime) {
  sim::SceneRunSpec spec;
  spec.objects = objects_named({"tall-box", "hex-prism"});
  spec.seed = 2;
  spec.layout.touching_share = 1.0;
  spec.calibration = sim::rig_as_built(sim::default_arm(), true, 1).as_calibration();
  spec.errors = sim::errors_at_level(1);
  robot::CycleLog log;
  const sim::SceneRunOutcome o = sim::run_sim_scene(spec, log);
  ASSERT_EQ(o.layout.size(), 2u);
  EXPECT_LT(sim::footprint_gap(o.layout[0], o.layout[1]), 1.0) << "the layout does not touch";
  for (const auto& a : o.attempts)
    std::printf("attempt: %s %d modelled %zu: %s\n", a.verdict.c_str(), a.true_object, a.cycle.scene.objects.size(),
                a.reason.c_str());
  EXPECT_TRUE(o.cleared) << o.reason;
  EXPECT_EQ(o.picked, 2);
  EXPECT_TRUE(o.knocked_off.empty());
}

// The height the sweep can see (engine/laser/stripe_reach.hpp) is where a rendered prism's top
// stops being seen: a top 6 mm under it gives laser points at its height, one 6 mm over it none.
TEST(StripeReach, APrismTopIsSeenBelowTheSweepsVisibleHeightAndNotAbove) {
  sim::SimRigSettings rs;
  const double reach = [&] {
    const sim::SimCapture probe = sim::simulate_capture(sim::make_hex_prism(30, 20), Pose::Identity(), rs);
    return sweep_visible_height(probe.capture.camera, *probe.capture.laser).value_or(0.0);
  }();
  std::printf("the plan's sweep sees up to %.1f mm\n", reach);
  ASSERT_GT(reach, 60.0);
  ASSERT_LT(reach + 6.0, rs.plan.workspace_size);
  for (const double over : {-6.0, 6.0}) {
    const double height = reach + over;
    const sim::SimCapture sc = sim::simulate_capture(sim::make_hex_prism(30, height), Pose::Identity(), rs);
    const LaserSurface laser = extract_laser_surface(sc.capture);
    double top = 0;
    for (const LaserPoint& p : laser.surface) top = std::max(top, p.world.z());
    std::printf("prism %.1f mm tall: highest laser point %.1f mm\n", height, top);
    if (over < 0) EXPECT_NEAR(top, height, 1.5) << "its top, under the visible height, is seen";
    else EXPECT_LT(top, reach) << "its top, over the visible height, cannot be seen";
  }
}

// What is aimed at and how high: ambiguous objects some view needs, largest first; raised to see
// 10 mm over an object's top, or over the full cube where the object reaches the lowered ceiling.
TEST(AimedSweep, AimsAtAmbiguousObjectsAndRaisesTheStripeOverTheirTop) {
  auto object = [](ObjectStatus status, double volume, double top, int views_needing) {
    SceneObject o;
    o.status = status;
    o.volume_mm3 = volume;
    o.hi = Eigen::Vector3d(10, 10, top);
    o.views_needing = views_needing;
    return o;
  };
  const std::vector<SceneObject> objects = {
      object(ObjectStatus::Confirmed, 9000, 40, -1), object(ObjectStatus::Ambiguous, 2000, 30, 3),
      object(ObjectStatus::Phantom, 5000, 30, 0), object(ObjectStatus::Ambiguous, 4000, 82, 10),
      object(ObjectStatus::Ambiguous, 3000, 20, 1)};
  robot::AimedSweepSettings s;
  EXPECT_EQ(robot::objects_to_aim_at(objects, s), (std::vector<size_t>{3, 4}));
  s.max_sweeps = 5;
  EXPECT_EQ(robot::objects_to_aim_at(objects, s), (std::vector<size_t>{3, 4, 1}));
  robot::SweepReach reach;
  reach.visible_height_mm = 75.0;
  reach.ceiling_mm = 83.0;
  reach.full_top_mm = 180.0;
  EXPECT_DOUBLE_EQ(robot::aimed_sweep_raise(objects[3], reach, s), 180.0 + 10.0 - 75.0) << "cut at the ceiling";
  EXPECT_DOUBLE_EQ(robot::aimed_sweep_raise(objects[4], reach, s), 0.0) << "seen to 75 mm, 20 mm tall";
  reach.visible_height_mm = 25.0;
  EXPECT_DOUBLE_EQ(robot::aimed_sweep_raise(objects[1], reach, s), 30.0 + 10.0 - 25.0);
  reach.visible_height_mm.reset();
  EXPECT_DOUBLE_EQ(robot::aimed_sweep_raise(objects[3], reach, s), 0.0) << "no laser: nothing to raise";
  // The candidates: one per heading, centred over the object, at the raised height.
  SceneObject box = object(ObjectStatus::Ambiguous, 4000, 50, 2);
  box.lo = Eigen::Vector3d(20, -40, 0);
  box.hi = Eigen::Vector3d(60, -20, 50);
  robot::AcquisitionPlan plan;
  const auto low = robot::aimed_sweep_candidates(plan, box, "box", s, 0.0);
  const auto high = robot::aimed_sweep_candidates(plan, box, "box", s, 30.0);
  ASSERT_EQ(low.size(), s.headings_deg.size());
  // Heading 0 sweeps along x over the 40 mm footprint and the margins; heading 90 along y over 20.
  EXPECT_EQ(low[0].poses.size(), size_t(std::floor((40.0 + 2 * s.margin_mm) / plan.laser_spacing)) + 1);
  EXPECT_EQ(low[2].poses.size(), size_t(std::floor((20.0 + 2 * s.margin_mm) / plan.laser_spacing)) + 1);
  const Pose mid_low = rigid_inverse(low[0].poses[low[0].poses.size() / 2]);
  const Pose mid_high = rigid_inverse(high[0].poses[high[0].poses.size() / 2]);
  EXPECT_NEAR(mid_high(2, 3) - mid_low(2, 3), 30.0, 1e-9) << "the camera rises by the raise";
  EXPECT_NEAR(mid_low(1, 3), -30.0, 1e-9) << "the sweep runs over the object's middle";
  // Sight: a tall neighbour's bounds between the camera and the top block it; a phantom's do not.
  std::vector<SceneObject> pair = {box, object(ObjectStatus::Confirmed, 9000, 100, -1)};
  pair[1].lo = Eigen::Vector3d(60, -40, 0);
  pair[1].hi = Eigen::Vector3d(90, -20, 100);
  const Eigen::Vector3d top(40, -30, 50), camera(160, -30, 260);
  EXPECT_TRUE(robot::sight_blocked(camera, top, pair, 0));
  pair[1].status = ObjectStatus::Phantom;
  EXPECT_FALSE(robot::sight_blocked(camera, top, pair, 0));
  EXPECT_FALSE(robot::sight_blocked(Eigen::Vector3d(-80, -30, 260), top, {pair[0]}, 0));
}

// A 95 mm bottle beside a 66 mm can (household scene seed 7 of two objects). On the rig as built
// the sweep sees up to about 75 mm: the bottle's top is never lit in view, the cube is lowered to
// the can's top, and the bottle, cut there, has 16 laser points and stays ambiguous. A sweep aimed
// at it, raised, confirms it and finds its top.
TEST(SceneRun, ABottleTallerThanTheSweepSeesGetsARaisedSweepOfItsOwn) {
  sim::SceneRunSpec spec;
  spec.objects = {*sim::household_object("can"), *sim::household_object("bottle")};
  spec.seed = 7;
  spec.calibration = sim::rig_as_built(sim::default_arm(), true, 1).as_calibration();
  spec.errors = sim::errors_at_level(1);
  robot::CycleLog log;
  const sim::SceneRunOutcome o = sim::run_sim_scene(spec, log);
  ASSERT_FALSE(o.attempts.empty());
  const robot::SceneAttempt& first = o.attempts[0].cycle;
  for (const SceneObject& so : first.scene.objects)
    std::printf("attempt 1: %s, laser %d, top %.1f mm: %s\n", object_status_name(so.status), so.laser_points,
                so.hi.z(), so.evidence.c_str());
  ASSERT_GE(first.ambiguous_before_aim, 1) << "the fixed sweep saw both: the scene no longer tests the aimed sweep";
  ASSERT_EQ(first.aimed_sweeps.size(), 1u);
  ASSERT_EQ(first.scene.objects.size(), 2u);
  for (const SceneObject& so : first.scene.objects) EXPECT_EQ(so.status, ObjectStatus::Confirmed) << so.evidence;
  const TriangleMesh bottle = transformed(o.layout[1].object.mesh, o.layout[1].world_from_object);
  Eigen::Vector3d lo, hi;
  mesh_bounds(bottle, lo, hi);
  double modelled_top = 0;
  for (const SceneObject& so : first.scene.objects) modelled_top = std::max(modelled_top, so.hi.z());
  EXPECT_NEAR(modelled_top, hi.z(), 3.0) << "the bottle's top";
  EXPECT_TRUE(o.cleared) << o.reason;
}

}  // namespace
}  // namespace beamgrasp
