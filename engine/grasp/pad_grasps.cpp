#include "engine/grasp/pad_grasps.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <tbb/parallel_for.h>

#include "engine/core/raycast.hpp"

namespace beamgrasp {

namespace {

constexpr int kCols = 7;   // rays across a pad's width
constexpr int kRows = 13;  // rays along its length, back from the tip (1.7 mm apart on 20 mm)

struct PadContact {
  double travel = 1e30;              // mm the jaw closes before it touches
  int rays = 0;                      // rays within the contact band
  int rows = 0, columns = 0;         // distinct rows (along the approach) and columns among them
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();  // means
};

// The pad of jaw `side` (0 at -y, closing along +y) at tool pose T, closing from `opening`.
PadContact close_pad(const RayScene& scene, const Pose& T, const Gripper& g, int side, double opening, double band) {
  const double sign = side == 0 ? -1.0 : 1.0;
  const Eigen::Vector3d dir = rotate_vector(T, Eigen::Vector3d(0, -sign, 0));
  double t[kCols * kRows];
  Eigen::Vector3d p[kCols * kRows], n[kCols * kRows];
  PadContact c;
  for (int i = 0; i < kCols; ++i)
    for (int k = 0; k < kRows; ++k) {
      const int idx = i * kRows + k;
      const Eigen::Vector3d o = transform_point(
          T, Eigen::Vector3d((i / double(kCols - 1) - 0.5) * g.jaw_width, sign * opening / 2, -g.jaw_length * k / (kRows - 1.0)));
      const RayHit h = scene.intersect(o, dir, 0.0, opening);
      t[idx] = h.hit ? h.t : 1e30;
      p[idx] = o + h.t * dir;
      n[idx] = h.normal;
      c.travel = std::min(c.travel, t[idx]);
    }
  if (c.travel >= 1e29) return c;
  bool row[kRows] = {}, column[kCols] = {};
  for (int idx = 0; idx < kCols * kRows; ++idx)
    if (t[idx] <= c.travel + band) {
      ++c.rays;
      c.point += p[idx];
      c.normal += n[idx];
      column[idx / kRows] = row[idx % kRows] = true;
    }
  c.rows = int(std::count(row, row + kRows, true));
  c.columns = int(std::count(column, column + kCols, true));
  c.point /= c.rays;
  if (c.normal.norm() > 1e-12) c.normal.normalize();
  return c;
}

struct Candidate {
  double axis_deg, offset, height;
  int axis_index;
  Pose pose;                          // re-centred between the contacts
  PadContact jaw[2];
  double width = 0;
  int score_rays = 0;                 // the smaller contact
};

// Why a closed candidate is no grasp, or "" when it is one.
std::string unsound(const Candidate& c, const Gripper& g, const PlanSettings& plan, const PadGraspSettings& s) {
  if (c.jaw[0].travel >= 1e29 || c.jaw[1].travel >= 1e29) return "pads: a jaw meets nothing";
  // Two rows at least (1.7 mm apart on a 20 mm pad) and two columns: a contact along the approach,
  // not a line on an edge.
  auto spread = [&](const PadContact& j) { return j.rays >= s.min_pad_rays && j.rows >= 2 && j.columns >= 2; };
  if (!spread(c.jaw[0]) || !spread(c.jaw[1])) return "pads: too little contact on a jaw";
  if (!(c.width > 0 && c.width <= g.max_opening)) return "pads: wider than the opening";
  if (!two_contact_force_closure(c.jaw[0].point, c.jaw[0].normal, c.jaw[1].point, c.jaw[1].normal, plan.friction))
    return "pads: no force closure";
  return "";
}

bool sound(const Candidate& c, const Gripper& g, const PlanSettings& plan, const PadGraspSettings& s) {
  return unsound(c, g, plan, s).empty();
}

}  // namespace

double pad_stop_width(const RayScene& scene, const Pose& grasp_pose, const Gripper& g) {
  const PadContact a = close_pad(scene, grasp_pose, g, 0, g.max_opening, 0.0);
  const PadContact b = close_pad(scene, grasp_pose, g, 1, g.max_opening, 0.0);
  if (a.travel >= 1e29 || b.travel >= 1e29) return 0.0;
  return g.max_opening - a.travel - b.travel;
}

namespace {

// The candidates: axes x offsets x heights about the surface's centre, each closed on the model
// (any core, same result).
std::vector<Candidate> closed_candidates(const RayScene& scene, const Eigen::Vector3d& centre, double top,
                                         const std::vector<double>& axes_deg, const Gripper& g, const PlanSettings& plan,
                                         const PadGraspSettings& s) {
  std::vector<Candidate> cands;
  for (size_t a = 0; a < axes_deg.size(); ++a)
    for (int o = -s.offsets; o <= s.offsets; ++o)
      for (int h = 0; h < s.heights; ++h) {
        const double height = table_margin(plan) + h * s.height_step_mm;
        if (h > 0 && height > top - plan.min_pad_overlap) break;
        cands.push_back({axes_deg[a], o * s.offset_step_mm, height, int(a), Pose::Identity(), {}, 0, 0});
      }
  const Eigen::Vector3d z(0, 0, -1);  // approach from above
  // Closes candidate c about the axis at `deg` through its tip.
  auto close_at = [&](Candidate& c, double deg) {
    const double th = deg * std::numbers::pi / 180.0;
    const Eigen::Vector3d y(std::cos(th), std::sin(th), 0), x = y.cross(z);
    Eigen::Matrix3d r;
    r << x, y, z;
    const Eigen::Vector3d tip(centre.x() + c.offset * x.x(), centre.y() + c.offset * x.y(), c.height);
    const Pose T = make_pose(r, tip);
    for (int side = 0; side < 2; ++side) c.jaw[side] = close_pad(scene, T, g, side, g.max_opening, s.contact_band_mm);
    if (c.jaw[0].travel >= 1e29 || c.jaw[1].travel >= 1e29) return;
    c.width = g.max_opening - c.jaw[0].travel - c.jaw[1].travel;
    // The jaws close symmetrically about the tip: centre it between the contacts.
    c.pose = make_pose(r, tip + 0.5 * (c.jaw[0].travel - c.jaw[1].travel) * y);
    c.score_rays = std::min(c.jaw[0].rays, c.jaw[1].rays);
    c.axis_deg = deg;
  };
  tbb::parallel_for(size_t(0), cands.size(), [&](size_t i) {
    Candidate& c = cands[i];
    c.width = -1;
    close_at(c, c.axis_deg);
    if (c.width < 0) return;
    // The jaws turned to meet the faces they touched: the closing axis along the two contacts'
    // normals (across the vertical). Between the fixed steps a face meets a 20 mm pad at one end
    // only; a thin edge a few millimetres high then leaves too few rays in contact.
    const Eigen::Vector3d across = c.jaw[1].normal - c.jaw[0].normal;
    const double turn = std::atan2(across.y(), across.x()) * 180.0 / std::numbers::pi - c.axis_deg;
    const double off = std::remainder(turn, 180.0);
    if (std::abs(off) < 1.0 || std::abs(off) > s.axis_step_deg || across.head<2>().norm() < 0.5) return;
    Candidate turned = c;
    turned.width = -1;
    close_at(turned, c.axis_deg + off);
    if (turned.width > 0 && turned.score_rays > c.score_rays) c = turned;
  });
  return cands;
}

// The closing axes tried (degrees about the vertical, in [0, 180)): every axis_step_deg, and across
// and along the sides of the footprint's smallest enclosing rectangle. A thin part lying flat (a
// wrench, scissors) meets the pads with an edge a few millimetres high: on an axis 5 degrees off
// its edge the 20 mm pad touches it at one end only, and the fixed steps alone missed the bar of a
// wrench lying at 57 degrees.
std::vector<double> closing_axes(const TriangleMesh& surface, const PadGraspSettings& s) {
  std::vector<double> axes;
  const int steps = std::max(1, int(std::lround(180.0 / s.axis_step_deg)));
  for (int a = 0; a < steps; ++a) axes.push_back(a * s.axis_step_deg);
  std::vector<cv::Point2f> footprint;
  footprint.reserve(surface.vertices.size());
  for (const Eigen::Vector3d& v : surface.vertices) footprint.emplace_back(float(v.x()), float(v.y()));
  if (footprint.size() < 3) return axes;
  const double side = cv::minAreaRect(footprint).angle;
  for (double extra : {side, side + 90.0}) {
    const double a = std::fmod(std::fmod(extra, 180.0) + 180.0, 180.0);
    const bool near = std::any_of(axes.begin(), axes.end(), [&](double b) {
      const double d = std::abs(a - b);
      return std::min(d, 180.0 - d) < 1.0;
    });
    if (!near) axes.push_back(a);
  }
  return axes;
}

// The sound candidates, best first: the larger smaller contact, then nearer the middle, lower, by
// axis; a width that leaves the open fingers no room beside the part last
// (PlanSettings::open_clearance). The others are counted by reason.
std::vector<size_t> ranked_candidates(const std::vector<Candidate>& cands, const Gripper& g, const PlanSettings& plan,
                                      const PadGraspSettings& s, std::map<std::string, int>& rejected) {
  std::vector<size_t> order;
  for (size_t i = 0; i < cands.size(); ++i) {
    const std::string why = unsound(cands[i], g, plan, s);
    if (why.empty()) order.push_back(i);
    else ++rejected[why];
  }
  const double roomy = g.max_opening - 2 * plan.open_clearance;
  std::sort(order.begin(), order.end(), [&](size_t i, size_t j) {
    const Candidate &a = cands[i], &b = cands[j];
    return std::make_tuple(a.width > roomy, -a.score_rays, std::abs(a.offset), a.height, a.axis_index) <
           std::make_tuple(b.width > roomy, -b.score_rays, std::abs(b.offset), b.height, b.axis_index);
  });
  return order;
}

// The same axis (within 3 degrees: a footprint axis or a turned candidate may lie beside a fixed
// step) and tips under 5 mm apart; or the same axis and the same squeeze, both jaws' contacts
// within 1 mm (one height step higher on a part the pads already cover whole).
bool repeats_one_of(const Candidate& c, const std::vector<const Candidate*>& taken) {
  const double cos_same = std::cos(3.0 * std::numbers::pi / 180.0);
  for (const Candidate* t : taken)
    if (std::abs(std::cos((t->axis_deg - c.axis_deg) * std::numbers::pi / 180.0)) >= cos_same &&
        ((t->pose.topRightCorner<3, 1>() - c.pose.topRightCorner<3, 1>()).norm() < 5.0 ||
         ((t->jaw[0].point - c.jaw[0].point).norm() < 1.0 && (t->jaw[1].point - c.jaw[1].point).norm() < 1.0)))
      return true;
  return false;
}

// The candidate as a grasp; its robustness the share of seeded pose errors (perturb_mm across,
// perturb_deg about the vertical) after which the pads still make a sound contact.
Grasp pad_grasp_of(const Candidate& c, size_t index, const RayScene& scene, const Gripper& g, const PlanSettings& plan,
                   const PadGraspSettings& s) {
  const double cell = (g.jaw_width / kCols) * (g.jaw_length / kRows);  // mm^2 a ray stands for
  Grasp gr;
  gr.world_from_tool = c.pose;
  gr.width = c.width;
  for (int side = 0; side < 2; ++side) {
    Contact& ct = gr.contacts[side];
    ct.point = ct.centroid = c.jaw[side].point;
    ct.normal = ct.patch_normal = c.jaw[side].normal;
    ct.area = c.jaw[side].rays * cell;
    ct.patch = -1;
  }
  gr.common_area = c.score_rays * cell;
  gr.force_closure = true;
  std::mt19937 rng(plan.seed + unsigned(index));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int trials = 20;
  int held = 0;
  for (int t = 0; t < trials; ++t) {
    const double ang = u(rng) * plan.perturb_deg * std::numbers::pi / 180.0;
    const Eigen::Vector3d shift(u(rng) * plan.perturb_mm, u(rng) * plan.perturb_mm, 0.0);
    Eigen::Matrix3d rz;
    rz = Eigen::AngleAxisd(ang, Eigen::Vector3d::UnitZ());
    const Pose T = make_pose(rz * c.pose.topLeftCorner<3, 3>(), c.pose.topRightCorner<3, 1>() + shift);
    Candidate p = c;
    for (int side = 0; side < 2; ++side) p.jaw[side] = close_pad(scene, T, g, side, g.max_opening, s.contact_band_mm);
    if (p.jaw[0].travel >= 1e29 || p.jaw[1].travel >= 1e29) continue;
    p.width = g.max_opening - p.jaw[0].travel - p.jaw[1].travel;
    held += sound(p, g, plan, s);
  }
  gr.robustness = double(held) / trials;
  return gr;
}

}  // namespace

std::vector<Grasp> pad_contact_grasps(const TriangleMesh& surface, const TriangleMesh& model, const Gripper& g,
                                      const PlanSettings& plan,
                                      const PadGraspSettings& s, int wanted, std::map<std::string, int>& rejected,
                                      const Neighbours* neighbours) {
  std::vector<Grasp> out;
  Eigen::Vector3d lo, hi;
  if (wanted <= 0 || !mesh_bounds(surface, lo, hi)) return out;
  RayScene scene;
  scene.add_mesh(surface, 1);
  scene.commit();
  const std::vector<Candidate> cands =
      closed_candidates(scene, 0.5 * (lo + hi), hi.z(), closing_axes(surface, s), g, plan, s);
  // Accepted in order: the approach clear, not a near-duplicate of one accepted.
  std::vector<const Candidate*> taken;
  for (size_t i : ranked_candidates(cands, g, plan, s, rejected)) {
    if (int(out.size()) >= wanted) break;
    const Candidate& c = cands[i];
    if (repeats_one_of(c, taken)) continue;
    if (const auto blocked = approach_blocked(model, c.pose, g, plan)) {
      ++rejected[std::string("pads: ") + rejection_text(*blocked)];
      continue;
    }
    // The neighbours see only the jaws' pose and opening: tested before the robustness trials
    // (40 pad closings a candidate), which a candidate blocked by a neighbour would waste.
    if (neighbours) {
      Grasp jaws;
      jaws.world_from_tool = c.pose;
      jaws.width = c.width;
      if (neighbour_in_the_way(jaws, *neighbours, g, plan)) {
        ++rejected[std::string("pads: ") + rejection_text(RejectReason::NeighbourInTheWay)];
        continue;
      }
    }
    taken.push_back(&c);
    out.push_back(pad_grasp_of(c, i, scene, g, plan, s));
  }
  return out;
}

}  // namespace beamgrasp
