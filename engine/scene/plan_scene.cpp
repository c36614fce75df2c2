#include "engine/scene/plan_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <optional>

#include <tbb/parallel_for.h>

#include "engine/observe/inward_excess.hpp"
#include "engine/pipeline/plan_capture.hpp"

namespace beamgrasp {

namespace {

// The gap between two boxes (0 where they overlap).
double box_gap(const SceneObject& a, const SceneObject& b) {
  const Eigen::Vector3d d = (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(0.0);
  return d.head<2>().norm();
}

// What the order weighs a grasp by: the planner's own terms (common area, capped where the pads
// are covered anyway; the pose perturbations it survives; the lever of the weight).
double grasp_quality(const Grasp& g, const Gripper& gripper, const PlanSettings& s) {
  const double pads = gripper.jaw_width * gripper.jaw_length;
  const double lever = s.gravity_lever_scale_mm > 0 ? g.gravity_lever_mm / s.gravity_lever_scale_mm : 0.0;
  return std::min(g.common_area, pads) / pads * std::max(g.robustness, 0.05) / (1 + lever * lever);
}

}  // namespace

ScenePlan plan_scene(const ModelResult& model, const Gripper& gripper, const PlanSettings& settings,
                     const ScenePlanSettings& ss) {
  ScenePlan out;
  SceneViews views{&model.silhouettes, &model.view_poses, ss.support};
  out.objects = separate_objects(model.mesh, model.laser, ss.objects, &model.beams, &model.combined,
                                 ss.test_views ? &views : nullptr);
  const int n = int(out.objects.size());
  if (n == 0) {
    out.reason = "the model holds no object of " + std::to_string(int(ss.objects.min_volume_mm3)) + " mm^3 or more";
    return out;
  }
  // Each object's neighbours as points on their surfaces, close enough that no finger passes
  // between two of them unseen.
  const double spacing = std::max(1.0, std::min(gripper.finger_thickness, gripper.jaw_width) / 2);
  std::vector<std::vector<Eigen::Vector3d>> samples{size_t(n)};
  for (int i = 0; i < n; ++i) samples[size_t(i)] = surface_samples(out.objects[size_t(i)].mesh, spacing);
  const EvidenceSettings evidence = evidence_settings_for(model);
  // Each confirmed object planned among its neighbours, the objects side by side (each plan is
  // its own: the same grasps in any order; the planner's own loops leave cores idle between them).
  std::vector<std::optional<PlanResult>> planned{size_t(n)};
  tbb::parallel_for(0, n, [&](int i) {
    if (out.objects[size_t(i)].status != ObjectStatus::Confirmed) return;
    Neighbours others;  // a phantom is no neighbour
    others.clearance_mm = ss.neighbour_clearance_mm;
    for (int k = 0; k < n; ++k)
      if (k != i && out.objects[size_t(k)].status != ObjectStatus::Phantom)
        others.points.insert(others.points.end(), samples[size_t(k)].begin(), samples[size_t(k)].end());
    planned[size_t(i)] = plan_grasp(out.objects[size_t(i)].mesh, gripper, settings, {}, &others);
  });
  for (int i = 0; i < n; ++i) {
    const SceneObject& o = out.objects[size_t(i)];
    ObjectPlan op;
    op.object = i;
    double nearest = 1e9;
    for (int k = 0; k < n; ++k)
      if (k != i && out.objects[size_t(k)].status != ObjectStatus::Phantom)
        nearest = std::min(nearest, box_gap(o, out.objects[size_t(k)]));
    char where[80];
    if (nearest < 1e8)
      std::snprintf(where, sizeof where, "%.0f mm from its nearest neighbour", nearest);
    else
      std::snprintf(where, sizeof where, "alone on the table");
    if (o.status != ObjectStatus::Confirmed) {
      op.reason = std::string("not planned on: ") + o.evidence;
      out.plans.push_back(std::move(op));
      continue;
    }
    op.plan = std::move(*planned[size_t(i)]);
    op.blocked_by_neighbours = op.plan.rejected[RejectReason::NeighbourInTheWay];
    for (const auto& [why, count] : op.plan.pad_rejected)
      if (why.find(rejection_text(RejectReason::NeighbourInTheWay)) != std::string::npos) op.blocked_by_neighbours += count;
    state_inward_excess(op.plan.grasps, op.plan, model.laser, evidence, gripper);
    char b[320];
    if (op.plan.grasps.empty()) {
      if (op.blocked_by_neighbours > 0)
        std::snprintf(b, sizeof b, "no clear grasp: all %d planned on it are blocked by a neighbour; %s",
                      op.blocked_by_neighbours, where);
      else
        std::snprintf(b, sizeof b, "no grasp: %s; %s", op.plan.reason.c_str(), where);
      op.reason = b;
    } else {
      const double room = std::clamp(nearest / 20.0, 0.25, 1.0);
      op.score = grasp_quality(op.plan.grasps.front(), gripper, settings) * room;
      std::snprintf(b, sizeof b,
                    "%zu clear grasps (%d blocked by a neighbour), the best %.0f mm^2 common, robustness %.2f, "
                    "lever %.1f mm; %s",
                    op.plan.grasps.size(), op.blocked_by_neighbours, op.plan.grasps.front().common_area,
                    op.plan.grasps.front().robustness, op.plan.grasps.front().gravity_lever_mm, where);
      op.reason = b;
    }
    out.plans.push_back(std::move(op));
  }
  std::stable_sort(out.plans.begin(), out.plans.end(), [](const ObjectPlan& a, const ObjectPlan& b) {
    return a.score > b.score;
  });
  for (const ObjectPlan& op : out.plans)
    for (const Grasp& g : op.plan.grasps) {
      out.ranked.push_back(g);
      out.ranked_object.push_back(op.object);
    }
  if (out.ranked.empty()) {
    out.reason = "no object has a grasp clear of its neighbours:";
    for (const ObjectPlan& op : out.plans) out.reason += " object " + std::to_string(op.object) + ": " + op.reason + ";";
    out.reason.pop_back();
  }
  return out;
}

}  // namespace beamgrasp
