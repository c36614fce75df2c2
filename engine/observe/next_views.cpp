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

// What the gain counts: each unobserved facet (by its area), or each unobserved model point (by
// its volume), with the lines along which the capture's views already tested it; `facet` of a
// unit is what a sweep must light to settle it.
struct GainUnits {
  std::vector<FacetState> state;
  std::vector<int> facet;
  std::vector<ModelPoint> points;  // the volumetric gain's units
};

// Within near_grasp_mm of a contact of the grasps in focus a unit weighs near_grasp_weight times more.
double grasp_weight(const GraspFocus& focus, const NextViewSettings& s, const Eigen::Vector3d& c) {
  for (const Eigen::Vector3d& g : focus.contacts)
    if ((g - c).norm() <= s.near_grasp_mm) return s.near_grasp_weight;
  return 1.0;
}

// The volumetric gain's units: the model's unobserved points, and the lines of sight of every
// capture view whose image holds each.
GainUnits unobserved_points(const TriangleMesh& surface, const std::vector<char>& unobserved, const Capture& capture,
                            const std::vector<Silhouette>& silhouettes, const GraspFocus& focus,
                            const NextViewSettings& s) {
  GainUnits u;
  const double spacing = s.volume_spacing_mm > 0 ? s.volume_spacing_mm : s.evidence.beam_size;
  const double voxel = spacing * spacing * spacing;
  for (const ModelPoint& p : model_points(surface, spacing))
    if (p.facet >= 0 && unobserved[size_t(p.facet)]) u.points.push_back(p);
  u.state.resize(u.points.size());
  u.facet.resize(u.points.size());
  tbb::parallel_for(size_t(0), u.points.size(), [&](size_t q) {
    FacetState& st = u.state[q];
    st.unobserved = true;
    st.area = voxel;
    st.weight = grasp_weight(focus, s, u.points[q].p) * voxel;
    u.facet[q] = u.points[q].facet;
    for (size_t i = 0; i < capture.views.size() && i < silhouettes.size(); ++i) {
      if (silhouettes[i].mask.empty()) continue;
      const View& v = capture.views[i];
      const CameraModel& cam = v.camera ? *v.camera : capture.camera;
      if (!inside_image(cam, v.camera_from_world, u.points[q].p, 0.0)) continue;
      u.state[q].lines.push_back((u.points[q].p - camera_centre(v.camera_from_world)).normalized());
    }
  });
  return u;
}

// The rim gain's units: every facet, the unobserved ones with the in-plane lines of the views on
// whose cone they lie.
GainUnits unobserved_facet_units(const Facets& facets, const std::vector<char>& unobserved, const Capture& capture,
                                 const std::vector<Silhouette>& silhouettes, const GraspFocus& focus,
                                 const NextViewSettings& s) {
  GainUnits u;
  const size_t nt = facets.area.size();
  u.state.resize(nt);
  u.facet.resize(nt);
  const ViewCones cones(capture, silhouettes, s.evidence);
  tbb::parallel_for(size_t(0), nt, [&](size_t f) {
    FacetState& st = u.state[f];
    const Eigen::Vector3d& c = facets.centroid[f];
    const Eigen::Vector3d& n = facets.normal[f];
    u.facet[f] = int(f);
    st.area = facets.area[f];
    st.unobserved = unobserved[f] != 0;
    if (!st.unobserved) return;
    st.weight = grasp_weight(focus, s, c) * st.area;
    for (size_t i = 0; i < cones.views(); ++i) {
      Eigen::Vector3d sight;
      if (!cones.on_cone(i, c, n, s.rim_cos, &sight)) continue;
      const Eigen::Vector3d l = in_plane(sight, n);
      if (!l.isZero()) st.lines.push_back(l);
    }
  });
  return u;
}

// What each candidate would settle (reach, in gain units) and, for a sweep, the facets it lights.
struct CandidateReach {
  std::vector<Reach> reach, sweep_facets;
};

CandidateReach candidate_reach(const TriangleMesh& surface, const Facets& facets, const std::vector<char>& observed,
                               const std::vector<char>& unobserved, const GainUnits& units, bool by_volume,
                               const Capture& capture, const std::vector<ViewCandidate>& candidates,
                               const NextViewSettings& s) {
  const size_t nt = facets.area.size();
  RayScene model_scene, observed_scene;
  model_scene.add_mesh(surface, 0);
  model_scene.commit();
  const bool any_observed = std::any_of(observed.begin(), observed.end(), [](char c) { return c != 0; });
  if (any_observed) observed_scene.add_mesh(facets_of(surface, observed), 0);
  observed_scene.commit();
  CandidateReach r;
  r.reach.resize(candidates.size());
  r.sweep_facets.resize(candidates.size());
  std::vector<std::vector<int>> points_of_facet;
  if (by_volume) {
    points_of_facet.resize(nt);
    for (size_t q = 0; q < units.points.size(); ++q) points_of_facet[size_t(units.points[q].facet)].push_back(int(q));
  }
  for (size_t k = 0; k < candidates.size(); ++k) {
    const ViewCandidate& v = candidates[k];
    if (v.poses.empty()) continue;
    if (v.kind == ViewCandidate::Kind::LaserSweep) {
      r.sweep_facets[k] = sweep_reach(v.poses, capture, facets, unobserved, model_scene, s);
      if (!by_volume) {
        r.reach[k] = r.sweep_facets[k];
        continue;
      }
      for (const auto& e : r.sweep_facets[k].units)
        for (int q : points_of_facet[size_t(e.first)]) r.reach[k].units.emplace_back(q, Eigen::Vector3d::Zero());
    } else {
      r.reach[k] = by_volume ? view_reach_points(v.poses.front(), capture.camera, units.points, observed_scene,
                                                 any_observed, s)
                             : view_reach(v.poses.front(), capture.camera, facets, units.state, observed_scene,
                                          any_observed, s);
    }
  }
  return r;
}

// The greedy choice over the candidates: what each would still settle, and taking one within the
// arm's time budget.
class GreedyChoice {
 public:
  GreedyChoice(const std::vector<ViewCandidate>& candidates, GainUnits& units, const CandidateReach& reach,
               const NextViewSettings& s, const MotionSeconds& motion_seconds, size_t facet_count, NextViewPlan& plan)
      : candidates_(candidates), units_(units), reach_(reach), s_(s), motion_seconds_(motion_seconds), plan_(plan),
        cos_new_(std::cos(s.new_line_deg * kDeg)), lit_(facet_count, 0), taken_(candidates.size(), 0) {}

  // The candidate's gain and area as things stand.
  ChosenView expected(size_t k) const {
    ChosenView c{k, 0, 0};
    for (const auto& e : reach_.reach[k].units)
      if (counts(candidates_[k], e)) {
        c.gain += units_.state[size_t(e.first)].weight;
        c.area += units_.state[size_t(e.first)].area;
      }
    return c;
  }

  // Takes a candidate when the arm can add it within the motion budget (false: passed over).
  bool take(ChosenView c) {
    if (motion_seconds_) {
      std::vector<size_t> order;
      for (const ChosenView& v : plan_.chosen) order.push_back(v.candidate);
      order.push_back(c.candidate);
      double seconds = 1e30;
      try {
        seconds = motion_seconds_(order);
      } catch (...) {
      }
      if (seconds > s_.max_motion_s) return false;
      plan_.motion_s = seconds;
    }
    const ViewCandidate& v = candidates_[c.candidate];
    if (v.kind == ViewCandidate::Kind::LaserSweep) {
      for (const auto& e : reach_.sweep_facets[c.candidate].units) lit_[size_t(e.first)] = 1;
    } else {
      for (const auto& e : reach_.reach[c.candidate].units)
        if (counts(v, e)) units_.state[size_t(e.first)].lines.push_back(e.second);
    }
    taken_[c.candidate] = 1;
    plan_.settled_weight += c.gain;
    plan_.chosen.push_back(c);
    return true;
  }

  // Each pad of the best grasp under the laser share first: the sweeps that would bring it to the
  // share, shortest first (the arm's time; then the most of the pad lit); the first the arm can
  // add is taken.
  void light_the_pads(const GraspFocus& focus, const Facets& facets, const std::vector<char>& observed) {
    const size_t nt = facets.area.size();
    for (size_t side = 0; side < focus.pads.size() && int(plan_.chosen.size()) < s_.max_extra; ++side) {
      double area = 0, seen = 0;
      std::vector<char> on_pad(nt, 0);
      for (int f : focus.pads[side]) {
        if (f < 0 || size_t(f) >= nt) continue;
        on_pad[size_t(f)] = 1;
        area += facets.area[size_t(f)];
        if (observed[size_t(f)] || lit_[size_t(f)]) seen += facets.area[size_t(f)];
      }
      if (area <= 0 || seen >= s_.pad_laser_share * area) continue;
      std::vector<std::pair<double, size_t>> lights;
      for (size_t k = 0; k < candidates_.size(); ++k) {
        if (taken_[k] || candidates_[k].kind != ViewCandidate::Kind::LaserSweep) continue;
        double a = 0;
        for (const auto& e : reach_.sweep_facets[k].units)
          if (on_pad[size_t(e.first)] && !lit_[size_t(e.first)]) a += facets.area[size_t(e.first)];
        if (seen + a >= s_.pad_laser_share * area) lights.emplace_back(a, k);
      }
      std::stable_sort(lights.begin(), lights.end(), [&](const auto& x, const auto& y) {
        const size_t fx = candidates_[x.second].poses.size(), fy = candidates_[y.second].poses.size();
        return fx != fy ? fx < fy : x.first > y.first;
      });
      for (const auto& [a, k] : lights) {
        ChosenView c = expected(k);
        c.for_pad = int(side);
        if (take(c)) break;
        ++plan_.passed_over;
      }
    }
  }

  // Then the largest gain first, until the count, the candidates or the gain run out.
  void choose_by_gain() {
    plan_.stopped = "budget";
    while (int(plan_.chosen.size()) < s_.max_extra) {
      ChosenView best;
      bool any = false;
      for (size_t k = 0; k < candidates_.size(); ++k) {
        if (taken_[k]) continue;
        const ChosenView c = expected(k);
        if (!any || c.gain > best.gain) best = c, any = true;
      }
      if (!any) {
        plan_.stopped = plan_.passed_over ? "motion budget" : "no candidates";
        break;
      }
      if (best.gain <= 0 || best.gain < s_.min_gain * plan_.unobserved_weight) {
        plan_.stopped = "gain under threshold";
        break;
      }
      if (!take(best)) {
        taken_[best.candidate] = 1;  // passed over: too far, or not reachable from the others
        ++plan_.passed_over;
      }
    }
  }

 private:
  // Whether a unit a candidate reaches still counts: not lit by a sweep taken, and (for a view)
  // along a line new for it.
  bool counts(const ViewCandidate& v, const std::pair<int, Eigen::Vector3d>& e) const {
    const FacetState& st = units_.state[size_t(e.first)];
    if (lit_[size_t(units_.facet[size_t(e.first)])]) return false;
    return v.kind == ViewCandidate::Kind::LaserSweep || line_is_new(st, e.second, cos_new_);
  }

  const std::vector<ViewCandidate>& candidates_;
  GainUnits& units_;
  const CandidateReach& reach_;
  const NextViewSettings& s_;
  const MotionSeconds& motion_seconds_;
  NextViewPlan& plan_;
  double cos_new_;
  std::vector<char> lit_, taken_;
};

}  // namespace

NextViewPlan choose_next_views(const TriangleMesh& surface, const SurfaceEvidence& evidence, const Capture& capture,
                               const std::vector<Silhouette>& silhouettes,
                               const GraspFocus& focus, const std::vector<ViewCandidate>& candidates,
                               const NextViewSettings& s,
                               const MotionSeconds& motion_seconds) {
  NextViewPlan plan;
  plan.gain = s.gain;
  const Facets facets = facet_geometry(surface);
  const bool by_volume = s.gain == NextViewGain::Volume;
  std::vector<char> observed = laser_observed(evidence);
  observed.resize(surface.triangles.size(), 0);
  const std::vector<char> unobserved = unobserved_facets(facets, evidence, s.table_mm);
  GainUnits units = by_volume ? unobserved_points(surface, unobserved, capture, silhouettes, focus, s)
                              : unobserved_facet_units(facets, unobserved, capture, silhouettes, focus, s);
  for (const FacetState& st : units.state) {
    if (!st.unobserved) continue;
    plan.unobserved_area += st.area;
    plan.unobserved_weight += st.weight;
  }
  if (candidates.empty()) {
    plan.stopped = "no candidates";
    return plan;
  }
  const CandidateReach reach =
      candidate_reach(surface, facets, observed, unobserved, units, by_volume, capture, candidates, s);
  GreedyChoice choice(candidates, units, reach, s, motion_seconds, surface.triangles.size(), plan);
  for (size_t k = 0; k < candidates.size(); ++k) plan.first_gains.push_back(choice.expected(k).gain);
  choice.light_the_pads(focus, facets, observed);
  choice.choose_by_gain();
  return plan;
}

}  // namespace beamgrasp
