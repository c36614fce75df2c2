#include "engine/grasp/grasp.hpp"

#include <cstdio>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>

#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include "engine/grasp/common_area.hpp"
#include "engine/grasp/pad_grasps.hpp"
#include "engine/grasp/patch_cast.hpp"

namespace beamgrasp {

namespace {

// A check's verdict on a candidate: its rejection, or nothing when it passes.
using Verdict = std::optional<RejectReason>;


// The closing line through `origin` along `y` meets patch a going -y and patch b going +y; cast(p,
// o, d) is the nearest hit on patch p (0 for a, 1 for b).
template <class Cast>
bool closing_contacts_by(const Facets& f, Cast&& cast, const Eigen::Vector3d& origin, const Eigen::Vector3d& y,
                         Contact& ca, Contact& cb) {
  const auto ha = cast(0, origin, Eigen::Vector3d(-y)), hb = cast(1, origin, y);
  if (!ha || !hb) return false;
  ca.point = origin - ha->t * y;
  ca.normal = f.normal[ha->facet];
  cb.point = origin + hb->t * y;
  cb.normal = f.normal[hb->facet];
  return true;
}

bool closing_contacts(const TriangleMesh& mesh, const Facets& f, const Patch& a, const Patch& b,
                      const Eigen::Vector3d& origin, const Eigen::Vector3d& y, Contact& ca, Contact& cb) {
  return closing_contacts_by(
      f, [&](int p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return cast_on_patch(mesh, p ? b : a, o, d); },
      origin, y, ca, cb);
}

// The same for many closing lines along one y: both patches binned along it once.
class ClosingLines {
 public:
  ClosingLines(const TriangleMesh& mesh, const Facets& f, const Patch& a, const Patch& b, const Eigen::Vector3d& y)
      : mesh_(mesh), f_(f), y_(y), a_(mesh, a, y), b_(mesh, b, y) {}
  bool contacts(const Eigen::Vector3d& origin, Contact& ca, Contact& cb) const {
    return closing_contacts_by(
        f_, [&](int p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return (p ? b_ : a_).cast(mesh_, o, d); },
        origin, y_, ca, cb);
  }

 private:
  const TriangleMesh& mesh_;
  const Facets& f_;
  Eigen::Vector3d y_;
  PatchAlongAxis a_, b_;
};

}  // namespace

namespace {

// A patch pair that may hold a grasp: patches a and b, their common projected area along the
// closing axis y (from a towards b).
struct Pair {
  int a, b;
  double area;
  Eigen::Vector3d y;
};

// A grasp being placed on one pair: the tool's axes (y closing, z approach) and the jaw tip.
struct Candidate {
  Grasp g;
  Eigen::Matrix3d rot;
  Eigen::Vector3d x, y, z;
  Eigen::Vector3d tip;   // the jaw tip centre (the tool origin)
  Eigen::Vector3d line;  // the closing line's point between the contacts: the tip until the pads are seated
};

// III.B steps 1-9: the patches big enough, their anti-parallel pairs, the common projected area of
// each (every core, same result), largest first. `no_pairs` says why there are none.
std::vector<Pair> anti_parallel_pairs(const PlanResult& r, const PlanSettings& s, std::string& no_pairs) {
  std::vector<int> big;
  for (int i = 0; i < int(r.patches.size()); ++i)
    if (r.patches[i].area >= s.min_patch_area) big.push_back(i);
  const double cos_par = std::cos(s.parallel_deg * std::numbers::pi / 180.0);
  std::vector<Pair> pairs;
  for (size_t i = 0; i < big.size(); ++i)
    for (size_t j = i + 1; j < big.size(); ++j) {
      const Patch &a = r.patches[big[i]], &b = r.patches[big[j]];
      if (a.normal.dot(b.normal) > -cos_par) continue;
      pairs.push_back({big[i], big[j], 0.0, (b.normal - a.normal).normalized()});
    }
  tbb::parallel_for(size_t(0), pairs.size(), [&](size_t k) {
    Pair& p = pairs[k];
    p.area = common_projected_area(r.surface, r.patches[p.a], r.patches[p.b], p.y);
  });
  no_pairs = pairs.empty() ? (big.size() < 2 ? "fewer than two flat patches above the area threshold"
                                             : "no anti-parallel patch pair")
                           : "";
  auto key = [&](const Pair& p) {
    double k = p.area;
    if (s.observed_weight > 0)
      k *= 1.0 + s.observed_weight * std::min(r.patches[p.a].laser_share, r.patches[p.b].laser_share);
    if (s.gravity_lever_scale_mm > 0) {
      const Eigen::Vector3d mid = 0.5 * (r.patches[p.a].centroid + r.patches[p.b].centroid);
      const double arm = gravity_lever(r.mass_centre, mid, p.y) / s.gravity_lever_scale_mm;
      k /= 1.0 + arm * arm;
    }
    return k;
  };
  std::stable_sort(pairs.begin(), pairs.end(), [&](const Pair& p, const Pair& q) { return key(p) > key(q); });
  return pairs;
}

// Steps 10-11: the jaw tip at the centroids' midpoint, the jaws parallel to the patches, approach
// from above. The closing line through the tip must meet both patches. Departure from the paper:
// when it does not (the centroid of a face with a hole lies in the hole), the tip moves to the
// nearest point, within a pad's half width, whose closing line meets both. The rejection, if any.
Verdict place_jaws(const PlanResult& r, const Facets& facets, const Pair& pr, const Gripper& gripper,
                   const PlanSettings& s, Candidate& c) {
  if (pr.area < s.min_common_area) return RejectReason::SmallCommonArea;
  const Patch &a = r.patches[pr.a], &b = r.patches[pr.b];
  const Eigen::Vector3d mid = 0.5 * (a.centroid + b.centroid);
  c.y = pr.y;
  if (std::abs(c.y.z()) > std::sin(s.steepest_closing_deg * std::numbers::pi / 180.0))
    return RejectReason::SteepClosingAxis;
  c.z = (-Eigen::Vector3d::UnitZ() - (-Eigen::Vector3d::UnitZ()).dot(c.y) * c.y).normalized();
  c.x = c.y.cross(c.z);
  c.rot.col(0) = c.x;
  c.rot.col(1) = c.y;
  c.rot.col(2) = c.z;
  Grasp& g = c.g;
  g.world_from_tool = make_pose(c.rot, mid);
  g.common_area = pr.area;
  Contact& c0 = g.contacts[0];
  Contact& c1 = g.contacts[1];
  c.tip = mid;
  bool met = closing_contacts(r.surface, facets, a, b, mid, c.y, c0, c1);
  const double reach = 0.5 * gripper.jaw_width;
  std::optional<ClosingLines> lines;  // up to 160 lines more: the patches binned along y
  if (!met) lines.emplace(r.surface, facets, a, b, c.y);
  for (double rad = 1.0; !met && rad <= reach + 1e-9; rad += 1.0)
    for (int k = 0; k < 16 && !met; ++k) {
      const double phi = 2 * std::numbers::pi * k / 16;
      const Eigen::Vector3d cand = mid + rad * (std::cos(phi) * c.x + std::sin(phi) * c.z);
      if (lines->contacts(cand, c0, c1)) {
        met = true;
        c.tip = cand;
      }
    }
  if (!met) return RejectReason::ClosingLineMissesPatch;
  g.world_from_tool = make_pose(c.rot, c.tip);
  c0.centroid = a.centroid;
  c0.patch_normal = a.normal;
  c0.area = a.area;
  c0.patch = pr.a;
  c1.centroid = b.centroid;
  c1.patch_normal = b.normal;
  c1.area = b.area;
  c1.patch = pr.b;
  g.width = (c1.point - c0.point).dot(c.y);
  return std::nullopt;
}

// The pads reach back from the tips along -z: enough of each patch must lie under them. Departure
// from the paper: on a thin part (a plate lying flat, 5 mm of edge) the centroids' midpoint leaves
// the pads mostly above the patches; the tip slides along the approach, in 0.5 mm steps, no
// further than the shallower patch's deepest point nor than the fingers keep clear of the table,
// until enough of both lies under the pads, and the closing line is taken there (the least slide
// that works). Then the width must fit the opening. The rejection, if any.
Verdict check_pads(const PlanResult& r, const Facets& facets, const Pair& pr, const Gripper& gripper,
                   const PlanSettings& s, Candidate& c) {
  const Patch &a = r.patches[pr.a], &b = r.patches[pr.b];
  Grasp& g = c.g;
  auto pad_overlap = [&](const Eigen::Vector3d& at, double* deepest) {
    bool ok = true;
    *deepest = 1e30;
    for (const Patch* pt : {&a, &b}) {
      double zmin = 1e30, zmax = -1e30;
      for (int f : pt->facets)
        for (int k = 0; k < 3; ++k) {
          const double zt = (r.surface.vertices[r.surface.triangles[f][k]] - at).dot(c.z);
          zmin = std::min(zmin, zt);
          zmax = std::max(zmax, zt);
        }
      *deepest = std::min(*deepest, zmax);
      ok = ok && std::min(0.0, zmax) - std::max(-gripper.jaw_length, zmin) >= s.min_pad_overlap;
    }
    return ok;
  };
  double deepest = 0;
  bool overlap = pad_overlap(c.tip, &deepest);
  if (!overlap) {
    double lowest = 1e30;  // the open fingers' lowest corner above the table, at this tip
    for (const Box& bx : finger_boxes(gripper, gripper.max_opening))
      for (int k = 0; k < 8; ++k) lowest = std::min(lowest, transform_point(make_pose(c.rot, c.tip), corner(bx, k)).z());
    const double room = c.z.z() < -1e-9 ? (lowest - table_margin(s)) / -c.z.z() : 1e30;  // descent allowed, mm
    const double limit = std::min(deepest, room);
    for (int step = 1; !overlap && limit > 0 && 0.5 * (step - 1) < limit; ++step) {
      const Eigen::Vector3d moved = c.tip + std::min(0.5 * step, limit) * c.z;
      Contact m0, m1;
      double unused = 0;
      if (!pad_overlap(moved, &unused) || !closing_contacts(r.surface, facets, a, b, moved, c.y, m0, m1)) continue;
      c.tip = moved;
      g.contacts[0].point = m0.point;
      g.contacts[0].normal = m0.normal;
      g.contacts[1].point = m1.point;
      g.contacts[1].normal = m1.normal;
      g.world_from_tool = make_pose(c.rot, c.tip);
      g.width = (g.contacts[1].point - g.contacts[0].point).dot(c.y);
      overlap = true;
    }
  }
  if (!overlap) return RejectReason::LittlePatchUnderPads;
  if (g.width > gripper.max_opening) return RejectReason::WiderThanOpening;
  if (g.width <= 0) return RejectReason::ContactsOutOfOrder;
  return std::nullopt;
}

// Our check 4: force closure on the actual contacts. The rejection, if any.
Verdict check_closure(const PlanSettings& s, Candidate& c) {
  const Contact &c0 = c.g.contacts[0], &c1 = c.g.contacts[1];
  const bool patches = s.closure_on_patch_normals;
  c.g.force_closure = two_contact_force_closure(c0.point, patches ? c0.patch_normal : c0.normal, c1.point,
                                                patches ? c1.patch_normal : c1.normal, s.friction);
  if (c.g.force_closure) return std::nullopt;
  return RejectReason::NoForceClosure;
}

// The jaws close from fully open: the whole pads, not just the closing line, must first meet the
// planned patches (a star's points in front of its inner faces stop them wider), on the smoothed
// surface the width was measured on (the beam grid's steps would stop them early).
Verdict check_pad_stop(const RayScene& surface, const Gripper& gripper, const PlanSettings& s, const Candidate& c) {
  const double stop = pad_stop_width(surface, c.g.world_from_tool, gripper);
  if (std::abs(stop - c.g.width) <= s.pad_stop_tolerance) return std::nullopt;
  spdlog::debug("pads stop at {:.2f} mm, the patches are {:.2f} mm apart", stop, c.g.width);
  return RejectReason::PadsMeetElsewhere;
}

// The facets of `surface` the pads can touch closing from fully open, with the tip anywhere from
// the closing line to `seat` past it along the approach: those whose box, in the tool frame on the
// closing line, meets the box the pads sweep (the jaw's width, the full opening, the jaw's length
// back from the deepest tip). Every pad ray runs inside that box, so its first hit is the whole
// surface's; and the scene holds a few hundred facets where the surface has 12,000 (200,000 at
// 0.5 mm beams), which Embree builds at a few million a second.
RayScene pad_region_scene(const TriangleMesh& surface, const Candidate& c, const Gripper& g, double seat) {
  constexpr double kMargin = 1e-3;  // mm, for the rounding of the frames
  const Eigen::Vector3d half(0.5 * g.jaw_width + kMargin, 0.5 * g.max_opening + kMargin, 0);
  const double z_lo = -g.jaw_length - kMargin, z_hi = std::max(0.0, seat) + kMargin;
  std::vector<Eigen::Vector3d> local(surface.vertices.size());
  for (size_t v = 0; v < local.size(); ++v) local[v] = c.rot.transpose() * (surface.vertices[v] - c.line);
  TriangleMesh near;
  std::vector<int> index(surface.vertices.size(), -1);
  for (const Eigen::Vector3i& t : surface.triangles) {
    Eigen::Vector3d lo = local[size_t(t[0])], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(local[size_t(t[k])]);
      hi = hi.cwiseMax(local[size_t(t[k])]);
    }
    if (lo.x() > half.x() || hi.x() < -half.x() || lo.y() > half.y() || hi.y() < -half.y() || lo.z() > z_hi ||
        hi.z() < z_lo)
      continue;
    Eigen::Vector3i nt;
    for (int k = 0; k < 3; ++k) {
      int& id = index[size_t(t[k])];
      if (id < 0) {
        id = int(near.vertices.size());
        near.vertices.push_back(surface.vertices[size_t(t[k])]);
      }
      nt[k] = id;
    }
    near.triangles.push_back(nt);
  }
  RayScene scene;
  scene.add_mesh(near, 1);
  scene.commit();
  return scene;
}

// How far the tip may go past the closing line along the approach (PlanSettings::pad_seat): the
// seat asked for, as far as the fingers' lowest corner keeps above the table when they come in
// opened no wider than the preshape allows (the approach check then decides how wide).
double seat_room(const Gripper& gripper, const PlanSettings& s, const Candidate& c) {
  const double wanted = std::max(0.0, s.pad_seat) * gripper.jaw_length;
  if (!(wanted > 0) || !(c.z.z() < -1e-9)) return 0.0;
  const double opening = std::min(gripper.max_opening, c.g.width + 2.0 * s.preshape_clearance);
  double lowest = 1e30;
  for (const Box& bx : finger_boxes(gripper, opening))
    for (int k = 0; k < 8; ++k) lowest = std::min(lowest, transform_point(make_pose(c.rot, c.line), corner(bx, k)).z());
  return std::clamp((lowest - table_margin(s)) / -c.z.z(), 0.0, wanted);
}

// Robustness: the object moved by a random rigid error; the jaws close along the same line. The
// perturbations are drawn in order from the one seeded stream; the trials then run on every core,
// each writing its own flag (an integer count: no thread-dependent rounding).
double robustness(const PlanResult& r, const Facets& facets, const Pair& pr, const PlanSettings& s, const Candidate& c,
                  std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int trials = std::max(0, s.robustness_trials);
  std::vector<Pose> inverse(static_cast<size_t>(trials));
  for (int t = 0; t < trials; ++t) {
    Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    if (axis.norm() < 1e-9) axis = Eigen::Vector3d::UnitZ();
    const double angle = u(rng) * s.perturb_deg * std::numbers::pi / 180.0;
    Eigen::Vector3d shift(u(rng), u(rng), u(rng));
    if (shift.norm() > 1) shift.normalize();
    // The closing line in the perturbed object's frame: object_from_world of the perturbation.
    const Eigen::Matrix3d rp = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
    inverse[size_t(t)] = rigid_inverse(make_pose(rp, s.perturb_mm * shift));
  }
  // Only facets a perturbed closing line can reach are cast on (the same hits, far fewer tests):
  // the perturbation P = (R, t) moves a facet point q onto the nominal line or the line misses it,
  // and |R q + t - q| <= angle |q| + |t|; a facet (centroid c, vertices within rho of c) is
  // reachable only if dist(c, line) - rho <= perturb_mm + angle (|c| + rho).
  const double max_angle = s.perturb_deg * std::numbers::pi / 180.0;
  auto reachable = [&](const Patch& p) {
    Patch near = p;
    near.facets.clear();
    for (int f : p.facets) {
      const Eigen::Vector3d& cf = facets.centroid[size_t(f)];
      double rho = 0;
      for (int k = 0; k < 3; ++k) rho = std::max(rho, (r.surface.vertices[r.surface.triangles[f][k]] - cf).norm());
      const Eigen::Vector3d off = cf - c.line;
      const double dist = (off - off.dot(c.y) * c.y).norm();
      if (dist - rho <= s.perturb_mm + max_angle * (cf.norm() + rho) + 1e-6) near.facets.push_back(f);
    }
    return near;
  };
  const Patch a_near = reachable(r.patches[pr.a]), b_near = reachable(r.patches[pr.b]);
  std::vector<char> held(static_cast<size_t>(trials), 0);
  tbb::parallel_for(0, trials, [&](int t) {
    const Pose& inv = inverse[size_t(t)];
    Contact p0, p1;
    held[size_t(t)] =
        closing_contacts(r.surface, facets, a_near, b_near, transform_point(inv, c.line), rotate_vector(inv, c.y), p0, p1) &&
        two_contact_force_closure(p0.point, s.closure_on_patch_normals ? a_near.normal : p0.normal, p1.point,
                                  s.closure_on_patch_normals ? b_near.normal : p1.normal, s.friction);
  });
  return trials > 0 ? double(std::count(held.begin(), held.end(), 1)) / trials : 0.0;
}

// The counts by the reasons' text: ties in most_common go to the first in the text's order.
std::map<std::string, int> by_text(const std::map<RejectReason, int>& counts) {
  std::map<std::string, int> out;
  for (const auto& [reason, n] : counts) out[rejection_text(reason)] += n;
  return out;
}

// The most common key of a rejection count.
std::string most_common(const std::map<std::string, int>& counts, const std::string& otherwise) {
  std::string why = otherwise;
  int most = 0;
  for (const auto& [k, n] : counts)
    if (n > most) {
      most = n;
      why = k;
    }
  return why;
}

}  // namespace

double gravity_lever(const std::optional<Eigen::Vector3d>& mass_centre, const Eigen::Vector3d& on_line,
                     const Eigen::Vector3d& y) {
  if (!mass_centre) return 0.0;
  return std::abs((*mass_centre - on_line).dot(y.cross(Eigen::Vector3d::UnitZ())));
}

bool fills_open_jaws(const Grasp& g, const Gripper& gripper, const PlanSettings& s) {
  return g.width > gripper.max_opening - 2 * s.open_clearance;
}

PlanResult plan_grasp(const TriangleMesh& model, const Gripper& gripper, const PlanSettings& s,
                      const std::vector<char>& facet_observed, const Neighbours* neighbours) {
  PlanResult r;
  // III.A: facets, flat patches.
  r.surface = smooth_surface(model, s.patches.smoothing_iterations);
  const Facets facets = facet_geometry(r.surface);
  const int count = group_facets(r.surface, facets, s.patches, r.labels);
  r.patches = make_patches(facets, r.labels, count);
  if (facet_observed.size() == r.surface.triangles.size())
    for (Patch& p : r.patches) {
      double seen = 0;
      for (int f : p.facets)
        if (facet_observed[size_t(f)]) seen += facets.area[size_t(f)];
      p.laser_share = p.area > 0 ? seen / p.area : 0.0;
    }
  // III.B: the pairs, largest common projected area first (weighted by what was observed, and by
  // how far from the part's centre of mass they would hold it).
  r.mass_centre = volume_centroid(model);
  std::string no_pairs;
  const std::vector<Pair> pairs = anti_parallel_pairs(r, s, no_pairs);
  r.pairs = int(pairs.size());

  // Each pair through the stages until top_k grasps are accepted; each stage says why it rejects.
  std::mt19937 rng(s.seed);
  // The pads' stop is cast into the surface the pads can reach from this candidate's closing line
  // (built when a candidate first gets that far, for every seat depth it tries).
  std::optional<RayScene> pad_scene;
  auto pad_stop = [&](const Candidate& c, const Gripper& open_to, double room) {
    if (!pad_scene) pad_scene.emplace(pad_region_scene(r.surface, c, gripper, room));
    return check_pad_stop(*pad_scene, open_to, s, c);
  };
  std::vector<Grasp> tight;  // accepted, but the part would fill the open jaws: ranked last
  for (const Pair& pr : pairs) {
    if (int(r.grasps.size()) >= s.top_k) break;
    Candidate c;
    Verdict why = place_jaws(r, facets, pr, gripper, s, c);
    if (!why) why = check_pads(r, facets, pr, gripper, s, c);
    if (!why) why = check_closure(s, c);
    // The pads seated past the closing line: the deepest of the full seat, half and none that
    // passes the approach and the pads' stop.
    c.line = c.tip;
    const double room = !why ? seat_room(gripper, s, c) : 0.0;
    std::vector<double> depths;
    if (room > 0.5) depths = {room, 0.5 * room};
    depths.push_back(0.0);
    const Verdict unplaced = why;
    pad_scene.reset();
    for (double depth : depths) {
      why = unplaced;
      c.tip = c.line + depth * c.z;
      c.g.world_from_tool = make_pose(c.rot, c.tip);
      c.g.approach_opening = 0;
      // The approach fully open; failing that, opened to the width and the clearance only (and the
      // pads' stop then checked from there, where they start closing). Neighbours, where there are
      // any, are checked with the model: the fingers and the closing span clear them.
      Gripper preshaped = gripper;
      const auto fingers_blocked = [&](const Gripper& open_to) -> Verdict {
        if (const Verdict v = approach_blocked(model, c.g.world_from_tool, open_to, s)) return v;
        if (neighbours && neighbour_in_the_way(c.g, *neighbours, gripper, s)) return RejectReason::NeighbourInTheWay;
        return std::nullopt;
      };
      if (!why) {
        why = fingers_blocked(gripper);
        const double narrow = c.g.width + 2.0 * s.preshape_clearance;
        if (why && fingers_hit(*why) && narrow < gripper.max_opening) {
          preshaped.max_opening = narrow;
          c.g.approach_opening = narrow;
          if (!fingers_blocked(preshaped))
            why.reset();
          else
            c.g.approach_opening = 0;
        }
      }
      if (!why) why = pad_stop(c, preshaped, room);
      if (!why || unplaced) break;
    }
    if (why) {
      ++r.rejected[*why];
      r.rejections.push_back({pr.a, pr.b, pr.area, *why});
      spdlog::debug("pair {}-{} (areas {:.0f}, {:.0f} mm^2, common {:.1f} mm^2): {}", pr.a, pr.b,
                    r.patches[pr.a].area, r.patches[pr.b].area, pr.area, rejection_text(*why));
      continue;
    }
    c.g.robustness = robustness(r, facets, pr, s, c, rng);
    (fills_open_jaws(c.g, gripper, s) ? tight : r.grasps).push_back(c.g);
  }
  // Departure from the paper: when the patch pairs give fewer grasps than asked for (a model whose
  // faces broke into small patches), close the pads on the model itself for the rest.
  std::vector<Grasp> tight_pads;
  if (s.pad_fallback && int(r.grasps.size()) < s.top_k)
    for (Grasp& g : pad_contact_grasps(r.surface, model, gripper, s, PadGraspSettings{}, s.top_k - int(r.grasps.size()),
                                       r.pad_rejected, neighbours))
      (fills_open_jaws(g, gripper, s) ? tight_pads : r.grasps).push_back(g);
  // Grasps with no room beside the open fingers only when nothing better was found.
  for (const auto* last : {&tight, &tight_pads})
    for (const Grasp& g : *last)
      if (int(r.grasps.size()) < s.top_k) r.grasps.push_back(g);
  for (Grasp& g : r.grasps) {
    const Eigen::Vector3d y = g.contacts[1].point - g.contacts[0].point;
    if (y.norm() > 0) g.gravity_lever_mm = gravity_lever(r.mass_centre, g.contacts[0].point, y.normalized());
  }
  // A pad grasp's contacts have no patch.
  r.pad_grasps = int(std::count_if(r.grasps.begin(), r.grasps.end(), [](const Grasp& g) { return g.contacts[0].patch < 0; }));
  r.tight_grasps = int(std::count_if(r.grasps.begin(), r.grasps.end(), [&](const Grasp& g) { return fills_open_jaws(g, gripper, s); }));
  if (r.grasps.empty())
    r.reason = !no_pairs.empty() ? no_pairs
                                 : "no grasp: every anti-parallel pair was rejected (most often: " +
                                       most_common(by_text(r.rejected), "no candidate passed") + ")";
  if (r.grasps.empty() && !r.pad_rejected.empty())
    r.reason += "; closing the pads on the model found none either (" + most_common(r.pad_rejected, "") + ")";
  // A thin part lying flat: say how little of its sides the pads can reach above the table, and
  // why it cannot be closed on across its thickness instead: that closing axis is near vertical,
  // and one jaw would need to be under the part, which lies on the table.
  Eigen::Vector3d lo, hi;
  constexpr double kThinSideMm = 6.0;
  if (r.grasps.empty() && mesh_bounds(model, lo, hi) && hi.z() - table_margin(s) < kThinSideMm) {
    char b[300];
    std::snprintf(b, sizeof b,
                  "; the model stands %.1f mm high, and the pads, kept %.1f mm above the table, meet at most %.1f mm "
                  "of its sides; across its thickness one jaw would have to pass under it, below the table",
                  hi.z(), table_margin(s), std::max(0.0, hi.z() - table_margin(s)));
    r.reason += b;
  }
  return r;
}

}  // namespace beamgrasp
