// What the extra silhouette views could reach at best (the next-best views' IoU targets): views chosen one by
// one by the true model IoU they give, from the candidates the arm reaches, with no time budget.
// The choice the product makes cannot see the truth; this bounds it. A measurement, not a check
// of the product, so it is disabled in the suite; run it with
//   BOUND_OBJECT=t-profile BOUND_POSE=flat BOUND_SPACE=default|wide build/tests/beamgrasp_tests
//     --gtest_also_run_disabled_tests --gtest_filter='NextViewsBound.*'
// (the capture is `capture --sim --object O --pose P --seed 1`'s; `wide` adds elevation 15 and
// ranges 250-450 mm to the candidate space; BOUND_REACH=any takes every candidate, reached or not).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "eval/evaluate.hpp"
#include "engine/model/model_pipeline.hpp"
#include "robot/cycle/extra_views.hpp"
#include "robot/sim/object_set.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/renderer.hpp"
#include "robot/sim/capture_renderer.hpp"
#include "robot/runs/sim_run.hpp"
#include "robot/sim/workcell.hpp"
#include "robot/view_candidates.hpp"

using namespace beamgrasp;

namespace {

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

}  // namespace

TEST(NextViewsBound, DISABLED_SilhouetteViewsChosenByTheTrueIoU) {
  const std::string name = env_or("BOUND_OBJECT", "t-profile");
  const sim::SimObject object = sim::sim_object(name);
  const Pose world_from_object = sim::object_pose(object.mesh, sim::pose_kind(env_or("BOUND_POSE", "flat")), 1);
  sim::SimRigSettings rig;
  rig.render.seed = 1;
  rig.robot_from_world = sim::default_robot_from_world();
  const sim::SimCapture fixed = sim::simulate_capture(object.mesh, world_from_object, rig);
  const TriangleMesh truth = transformed(object.mesh, world_from_object);
  auto iou_of = [&](const Capture& c) {
    const ModelResult m = build_model(c, {});
    return evaluate_model(m.beams, m.combined, m.mesh, truth).iou;
  };

  // The candidates the arm reaches from rest, as capture --views auto finds them.
  robot::CandidateSpace space;
  if (env_or("BOUND_SPACE", "default") == "wide") {
    space.elevations_deg = {10, 15, 20, 35, 50, 70};
    space.ranges_mm = {250, 300, 350, 400, 450};
  }
  space.sweep_headings_deg.clear();
  sim::WorkcellSettings ws;
  ws.build_seed = 0;
  sim::SimWorkcell cell(sim::default_arm(), object.mesh, world_from_object, ws);
  const robot::Rig arm = cell.rig(cell.as_built.as_calibration());
  const robot::Joints rest = cell.robot.state().joints;
  Eigen::Vector3d centre = world_from_object.topRightCorner<3, 1>();
  centre.z() = 0;
  // BOUND_REACH=any: every candidate, reached or not (what the arm's reach costs).
  std::vector<ViewCandidate> views = robot::candidate_views(rig.plan, centre, 40, space);
  if (env_or("BOUND_REACH", "arm") != "any") views = robot::reachable_candidates(arm, rest, views, 20.0);
  ASSERT_FALSE(views.empty());

  // Each rendered once, as add_next_best_views renders a view.
  const sim::SimScene scene(truth);
  std::vector<View> rendered;
  for (const ViewCandidate& v : views) {
    View view;
    view.camera_from_world = v.poses.front();
    view.image = scene.render_gray(fixed.capture.camera, view.camera_from_world, rig.render);
    rendered.push_back(std::move(view));
  }
  auto with = [&](const std::vector<size_t>& chosen) {
    Capture c = fixed.capture;
    for (size_t k : chosen) c.views.push_back(rendered[k]);
    return c;
  };
  std::vector<size_t> every(views.size());
  for (size_t k = 0; k < views.size(); ++k) every[k] = k;
  const double iou_fixed = iou_of(fixed.capture);
  std::printf("%s %s, %s space, %s reach: fixed plan IoU %.3f; all %zu views %.3f\n", name.c_str(),
              env_or("BOUND_POSE", "flat").c_str(), env_or("BOUND_SPACE", "default").c_str(),
              env_or("BOUND_REACH", "arm").c_str(), iou_fixed, views.size(), iou_of(with(every)));

  std::vector<size_t> chosen;
  double best_so_far = iou_fixed;
  for (int step = 0; step < 6; ++step) {
    double best = -1;
    size_t pick = 0;
    for (size_t k = 0; k < views.size(); ++k) {
      std::vector<size_t> trial = chosen;
      trial.push_back(k);
      const double iou = iou_of(with(trial));
      if (iou > best) best = iou, pick = k;
    }
    chosen.push_back(pick);
    std::vector<ViewCandidate> flown;
    for (size_t k : chosen) flown.push_back(views[k]);
    flown = robot::in_motion_order(std::move(flown), centre);
    double seconds = -1;  // -1: the arm cannot take them
    try {
      seconds = robot::extra_views_motion_s(arm, rest, flown, 20.0);
    } catch (...) {
    }
    std::printf("  %d: %s -> IoU %.3f, the arm %.1f s from rest and back\n", step + 1, views[pick].name.c_str(), best,
                seconds);
    best_so_far = std::max(best_so_far, best);
  }
  // The rig is exact: a view only carves what is not there, so the best view raises the IoU.
  EXPECT_GT(best_so_far, iou_fixed);
}
