#include "engine/observe/next_views.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <tbb/parallel_for.h>

#include "engine/core/camera.hpp"
#include "engine/grasp/patches.hpp"
#include "engine/core/raycast.hpp"

namespace beamgrasp {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A line of sight's direction within the facet's tangent plane (unit), or zero when the line
// runs along the normal. Two lines test the same thing when these are parallel either way.
Eigen::Vector3d in_plane(const Eigen::Vector3d& sight, const Eigen::Vector3d& n) {
  const Eigen::Vector3d t = sight - sight.dot(n) * n;
  const double len = t.norm();
  return len > 1e-9 ? Eigen::Vector3d(t / len) : Eigen::Vector3d::Zero();
}

bool inside_image(const CameraModel& cam, const Pose& camera_from_world, const Eigen::Vector3d& p, double margin) {
  const auto uv = project(cam, camera_from_world, p);
  return uv && uv->x() >= margin && uv->y() >= margin && uv->x() <= cam.width - 1 - margin &&
         uv->y() <= cam.height - 1 - margin;
}

TriangleMesh facets_of(const TriangleMesh& surface, const std::vector<char>& keep) {
  TriangleMesh out;
  out.vertices = surface.vertices;
  for (size_t f = 0; f < surface.triangles.size(); ++f)
    if (keep[f]) out.triangles.push_back(surface.triangles[f]);
  return out;
}

struct FacetState {
  bool unobserved = false;
  double area = 0, weight = 0;
  std::vector<Eigen::Vector3d> lines;  // in-plane directions of the lines of sight that tested it
};

bool line_is_new(const FacetState& f, const Eigen::Vector3d& line, double cos_new) {
  for (const Eigen::Vector3d& l : f.lines)
    if (std::abs(l.dot(line)) > cos_new) return false;
  return true;
}

// What one candidate would test: (unit, line) for a view, (unit, zero) for a sweep. A unit is what
// the gain counts: a facet (the line within its plane) or, for the volumetric gain, a model point
// (the line of sight itself).
struct Reach {
  std::vector<std::pair<int, Eigen::Vector3d>> units;
};

Reach view_reach(const Pose& camera_from_world, const CameraModel& cam, const Facets& facets,
                 const std::vector<FacetState>& state, const RayScene& observed, bool any_observed,
                 const NextViewSettings& s) {
  const Eigen::Vector3d eye = camera_centre(camera_from_world);
  const size_t nt = facets.area.size();
  std::vector<char> hit(nt, 0);
  std::vector<Eigen::Vector3d> line(nt, Eigen::Vector3d::Zero());
  tbb::parallel_for(size_t(0), nt, [&](size_t f) {
    if (!state[f].unobserved) return;
    const Eigen::Vector3d& c = facets.centroid[f];
    const Eigen::Vector3d& n = facets.normal[f];
    const Eigen::Vector3d sight = (c - eye).normalized();
    if (std::abs(n.dot(sight)) > s.rim_cos) return;
    if (!inside_image(cam, camera_from_world, c, s.image_margin_px)) return;
    // Just outside the facet: where the rim would be, if the facet is the true surface.
    const Eigen::Vector3d p = c + 0.5 * s.evidence.beam_size * n;
    const Eigen::Vector3d dir = (p - eye).normalized();
    if (any_observed && observed.occluded(eye, dir, 0.0, 1e30)) return;
    const Eigen::Vector3d l = in_plane(sight, n);
    if (l.isZero()) return;
    hit[f] = 1;
    line[f] = l;
  });
  Reach r;
  for (size_t f = 0; f < nt; ++f)
    if (hit[f]) r.units.emplace_back(int(f), line[f]);
  return r;
}

// The volumetric gain's view reach: the unobserved model points (index into `points`) a view could
// carve, each with its line of sight: the point lies in the image, and nothing the laser observed
// stands anywhere on its line (observed material, before the point or behind it, keeps its pixel
// inside the silhouette).
Reach view_reach_points(const Pose& camera_from_world, const CameraModel& cam, const std::vector<ModelPoint>& points,
                        const RayScene& observed, bool any_observed, const NextViewSettings& s) {
  const Eigen::Vector3d eye = camera_centre(camera_from_world);
  const size_t np = points.size();
  std::vector<char> hit(np, 0);
  std::vector<Eigen::Vector3d> line(np, Eigen::Vector3d::Zero());
  tbb::parallel_for(size_t(0), np, [&](size_t q) {
    const Eigen::Vector3d& p = points[q].p;
    if (!inside_image(cam, camera_from_world, p, s.image_margin_px)) return;
    const Eigen::Vector3d dir = (p - eye).normalized();
    if (any_observed && observed.occluded(eye, dir, 0.0, 1e30)) return;
    hit[q] = 1;
    line[q] = dir;
  });
  Reach r;
  for (size_t q = 0; q < np; ++q)
    if (hit[q]) r.units.emplace_back(int(q), line[q]);
  return r;
}

Reach sweep_reach(const std::vector<Pose>& frames, const Capture& capture, const Facets& facets,
                  const std::vector<char>& unobserved, const RayScene& model, const NextViewSettings& s) {
  Reach r;
  if (!capture.laser || frames.empty()) return r;
  const Laser& laser = *capture.laser;
  const Eigen::Vector3d origin_c = laser.origin_in_camera.value_or(Eigen::Vector3d::Zero());
  struct Sheet {
    Eigen::Vector3d eye, origin, normal;
    double d;
  };
  std::vector<Sheet> sheets;
  for (const Pose& P : frames) {
    const Pose world_from_camera = rigid_inverse(P);
    Sheet sh;
    sh.eye = camera_centre(P);
    sh.origin = laser.origin_in_camera ? transform_point(world_from_camera, origin_c) : sh.eye;
    sh.normal = rotate_vector(world_from_camera, laser.plane_in_camera.head<3>()).normalized();
    const Eigen::Vector3d on_plane = transform_point(world_from_camera, -laser.plane_in_camera[3] *
                                                                            laser.plane_in_camera.head<3>());
    sh.d = -sh.normal.dot(on_plane);
    sheets.push_back(sh);
  }
  // Half the largest step between neighbouring sheets: a facet farther from every sheet is off the sweep.
  double step = 0.5;
  for (size_t j = 1; j < sheets.size(); ++j)
    step = std::max(step, std::abs(sheets[j].normal.dot(sheets[j - 1].origin) + sheets[j].d));
  const CameraModel& cam = capture.camera;
  const size_t nt = facets.area.size();
  std::vector<char> hit(nt, 0);
  tbb::parallel_for(size_t(0), nt, [&](size_t f) {
    if (!unobserved[f]) return;
    const Eigen::Vector3d& c = facets.centroid[f];
    const Eigen::Vector3d& n = facets.normal[f];
    size_t best = 0;
    double best_d = 1e30;
    for (size_t j = 0; j < sheets.size(); ++j) {
      const double d = std::abs(sheets[j].normal.dot(c) + sheets[j].d);
      if (d < best_d) best_d = d, best = j;
    }
    if (best_d > step) return;
    const Sheet& sh = sheets[best];
    const Eigen::Vector3d to_eye = (sh.eye - c).normalized(), to_light = (sh.origin - c).normalized();
    if (n.dot(to_eye) < s.facing_cos || n.dot(to_light) < s.facing_cos) return;
    if (!inside_image(cam, frames[best], c, s.image_margin_px)) return;
    const Eigen::Vector3d p = c + 0.3 * n;
    if (model.occluded(p, (sh.eye - p).normalized(), 0.0, (sh.eye - p).norm())) return;
    if (model.occluded(p, (sh.origin - p).normalized(), 0.0, (sh.origin - p).norm())) return;
    hit[f] = 1;
  });
  for (size_t f = 0; f < nt; ++f)
    if (hit[f]) r.units.emplace_back(int(f), Eigen::Vector3d::Zero());
  return r;
}

}  // namespace

NextViewPlan choose_next_views(const TriangleMesh& surface, const SurfaceEvidence& evidence, const Capture& capture,
                               const std::vector<Silhouette>& silhouettes,
                               const GraspFocus& focus, const std::vector<ViewCandidate>& candidates,
                               const NextViewSettings& s,
                               const MotionSeconds& motion_seconds) {
  NextViewPlan plan;
  plan.gain = s.gain;
  const Facets facets = facet_geometry(surface);
  const size_t nt = surface.triangles.size();
  const bool by_volume = s.gain == NextViewGain::Volume;
  std::vector<char> observed = laser_observed(evidence);
  observed.resize(nt, 0);
  const std::vector<char> unobserved = unobserved_facets(facets, evidence, s.table_mm);
  auto grasp_weight = [&](const Eigen::Vector3d& c) {
    for (const Eigen::Vector3d& g : focus.contacts)
      if ((g - c).norm() <= s.near_grasp_mm) return s.near_grasp_weight;
    return 1.0;
  };
  // What the gain counts: each unobserved facet (by its area), or each unobserved model point (by
  // its volume); `facet` is what a sweep must light to settle it.
  std::vector<FacetState> state;
  std::vector<int> unit_facet;
  std::vector<ModelPoint> points;
  if (by_volume) {
    const double spacing = s.volume_spacing_mm > 0 ? s.volume_spacing_mm : s.evidence.beam_size;
    const double voxel = spacing * spacing * spacing;
    for (const ModelPoint& p : model_points(surface, spacing))
      if (p.facet >= 0 && unobserved[size_t(p.facet)]) points.push_back(p);
    state.resize(points.size());
    unit_facet.resize(points.size());
    // The lines each point was tested along: every capture view whose image holds it.
    tbb::parallel_for(size_t(0), points.size(), [&](size_t q) {
      FacetState& st = state[q];
      st.unobserved = true;
      st.area = voxel;
      st.weight = grasp_weight(points[q].p) * voxel;
      unit_facet[q] = points[q].facet;
      for (size_t i = 0; i < capture.views.size() && i < silhouettes.size(); ++i) {
        if (silhouettes[i].mask.empty()) continue;
        const View& v = capture.views[i];
        const CameraModel& cam = v.camera ? *v.camera : capture.camera;
        if (!inside_image(cam, v.camera_from_world, points[q].p, 0.0)) continue;
        st.lines.push_back((points[q].p - camera_centre(v.camera_from_world)).normalized());
      }
    });
  } else {
    state.resize(nt);
    unit_facet.resize(nt);
    const ViewCones cones(capture, silhouettes, s.evidence);
    tbb::parallel_for(size_t(0), nt, [&](size_t f) {
      FacetState& st = state[f];
      const Eigen::Vector3d& c = facets.centroid[f];
      const Eigen::Vector3d& n = facets.normal[f];
      unit_facet[f] = int(f);
      st.area = facets.area[f];
      st.unobserved = unobserved[f] != 0;
      if (!st.unobserved) return;
      st.weight = grasp_weight(c) * st.area;
      for (size_t i = 0; i < cones.views(); ++i) {
        Eigen::Vector3d sight;
        if (!cones.on_cone(i, c, n, s.rim_cos, &sight)) continue;
        const Eigen::Vector3d l = in_plane(sight, n);
        if (!l.isZero()) st.lines.push_back(l);
      }
    });
  }
  for (const FacetState& st : state) {
    if (!st.unobserved) continue;
    plan.unobserved_area += st.area;
    plan.unobserved_weight += st.weight;
  }
  if (candidates.empty()) {
    plan.stopped = "no candidates";
    return plan;
  }
  RayScene model_scene, observed_scene;
  model_scene.add_mesh(surface, 0);
  model_scene.commit();
  const bool any_observed = std::any_of(observed.begin(), observed.end(), [](char c) { return c != 0; });
  if (any_observed) observed_scene.add_mesh(facets_of(surface, observed), 0);
  observed_scene.commit();

  // reach: the units each candidate would settle; sweep_facets: the facets each sweep lights.
  std::vector<Reach> reach(candidates.size()), sweep_facets(candidates.size());
  std::vector<std::vector<int>> points_of_facet;
  if (by_volume) {
    points_of_facet.resize(nt);
    for (size_t q = 0; q < points.size(); ++q) points_of_facet[size_t(points[q].facet)].push_back(int(q));
  }
  for (size_t k = 0; k < candidates.size(); ++k) {
    const ViewCandidate& v = candidates[k];
    if (v.poses.empty()) continue;
    if (v.kind == ViewCandidate::Kind::LaserSweep) {
      sweep_facets[k] = sweep_reach(v.poses, capture, facets, unobserved, model_scene, s);
      if (!by_volume) {
        reach[k] = sweep_facets[k];
        continue;
      }
      for (const auto& e : sweep_facets[k].units)
        for (int q : points_of_facet[size_t(e.first)]) reach[k].units.emplace_back(q, Eigen::Vector3d::Zero());
    } else {
      reach[k] = by_volume ? view_reach_points(v.poses.front(), capture.camera, points, observed_scene, any_observed, s)
                           : view_reach(v.poses.front(), capture.camera, facets, state, observed_scene, any_observed, s);
    }
  }

  const double cos_new = std::cos(s.new_line_deg * kDeg);
  std::vector<char> lit(nt, 0), taken(candidates.size(), 0);
  auto counts = [&](const ViewCandidate& v, const std::pair<int, Eigen::Vector3d>& e) {
    const FacetState& st = state[size_t(e.first)];
    if (lit[size_t(unit_facet[size_t(e.first)])]) return false;
    return v.kind == ViewCandidate::Kind::LaserSweep || line_is_new(st, e.second, cos_new);
  };
  auto expected = [&](size_t k) {
    ChosenView c{k, 0, 0};
    for (const auto& e : reach[k].units)
      if (counts(candidates[k], e)) {
        c.gain += state[size_t(e.first)].weight;
        c.area += state[size_t(e.first)].area;
      }
    return c;
  };
  for (size_t k = 0; k < candidates.size(); ++k) plan.first_gains.push_back(expected(k).gain);
  // Takes a candidate when the arm can add it within the motion budget (false: passed over).
  auto take = [&](ChosenView c) {
    if (motion_seconds) {
      std::vector<size_t> order;
      for (const ChosenView& v : plan.chosen) order.push_back(v.candidate);
      order.push_back(c.candidate);
      double seconds = 1e30;
      try {
        seconds = motion_seconds(order);
      } catch (...) {
      }
      if (seconds > s.max_motion_s) return false;
      plan.motion_s = seconds;
    }
    const ViewCandidate& v = candidates[c.candidate];
    if (v.kind == ViewCandidate::Kind::LaserSweep) {
      for (const auto& e : sweep_facets[c.candidate].units) lit[size_t(e.first)] = 1;
    } else {
      for (const auto& e : reach[c.candidate].units)
        if (counts(v, e)) state[size_t(e.first)].lines.push_back(e.second);
    }
    taken[c.candidate] = 1;
    plan.settled_weight += c.gain;
    plan.chosen.push_back(c);
    return true;
  };

  // The best grasp's pads first.
  for (size_t side = 0; side < focus.pads.size() && int(plan.chosen.size()) < s.max_extra; ++side) {
    double area = 0, seen = 0;
    std::vector<char> on_pad(nt, 0);
    for (int f : focus.pads[side]) {
      if (f < 0 || size_t(f) >= nt) continue;
      on_pad[size_t(f)] = 1;
      area += facets.area[size_t(f)];
      if (observed[size_t(f)] || lit[size_t(f)]) seen += facets.area[size_t(f)];
    }
    if (area <= 0 || seen >= s.pad_laser_share * area) continue;
    // The sweeps that would bring the pad to the share, shortest first (the arm's time; then the
    // most of the pad lit); the first the arm can add is taken.
    std::vector<std::pair<double, size_t>> lights;
    for (size_t k = 0; k < candidates.size(); ++k) {
      if (taken[k] || candidates[k].kind != ViewCandidate::Kind::LaserSweep) continue;
      double a = 0;
      for (const auto& e : sweep_facets[k].units)
        if (on_pad[size_t(e.first)] && !lit[size_t(e.first)]) a += facets.area[size_t(e.first)];
      if (seen + a >= s.pad_laser_share * area) lights.emplace_back(a, k);
    }
    std::stable_sort(lights.begin(), lights.end(), [&](const auto& x, const auto& y) {
      const size_t fx = candidates[x.second].poses.size(), fy = candidates[y.second].poses.size();
      return fx != fy ? fx < fy : x.first > y.first;
    });
    for (const auto& [a, k] : lights) {
      ChosenView c = expected(k);
      c.for_pad = int(side);
      if (take(c)) break;
      ++plan.passed_over;
    }
  }

  plan.stopped = "budget";
  while (int(plan.chosen.size()) < s.max_extra) {
    ChosenView best;
    bool any = false;
    for (size_t k = 0; k < candidates.size(); ++k) {
      if (taken[k]) continue;
      const ChosenView c = expected(k);
      if (!any || c.gain > best.gain) best = c, any = true;
    }
    if (!any) {
      plan.stopped = plan.passed_over ? "motion budget" : "no candidates";
      break;
    }
    if (best.gain <= 0 || best.gain < s.min_gain * plan.unobserved_weight) {
      plan.stopped = "gain under threshold";
      break;
    }
    if (!take(best)) {
      taken[best.candidate] = 1;  // passed over: too far, or not reachable from the others
      ++plan.passed_over;
    }
  }
  return plan;
}

}  // namespace beamgrasp
