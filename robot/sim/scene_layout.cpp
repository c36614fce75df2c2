#include "robot/sim/scene_layout.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/physics_hold.hpp"

namespace beamgrasp::sim {

namespace {

using Outline = std::vector<Eigen::Vector2d>;  // convex, counter-clockwise

Outline footprint(const PlacedObject& p) {
  std::vector<cv::Point2f> pts;
  pts.reserve(p.object.mesh.vertices.size());
  for (const auto& v : p.object.mesh.vertices) {
    const Eigen::Vector3d w = transform_point(p.world_from_object, v);
    pts.emplace_back(float(w.x()), float(w.y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(pts, hull, /*clockwise=*/false);
  Outline out;
  for (const auto& h : hull) out.emplace_back(h.x, h.y);
  return out;
}

// The largest separation of two convex outlines along their edges' normals: > 0 where they are
// apart (a separating axis), <= 0 where they overlap.
double separation(const Outline& a, const Outline& b) {
  double best = -1e30;
  for (int pass = 0; pass < 2; ++pass) {
    const Outline& p = pass == 0 ? a : b;
    const Outline& q = pass == 0 ? b : a;
    for (size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d e = p[(i + 1) % p.size()] - p[i];
      if (e.norm() < 1e-12) continue;
      const Eigen::Vector2d n = Eigen::Vector2d(e.y(), -e.x()).normalized();  // outward for counter-clockwise
      double own = -1e30, other = 1e30;
      for (const auto& v : p) own = std::max(own, n.dot(v));
      for (const auto& v : q) other = std::min(other, n.dot(v));
      best = std::max(best, other - own);
    }
  }
  return best;
}

double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double outline_gap(const Outline& a, const Outline& b) {
  if (separation(a, b) <= 0) return 0.0;
  double d = 1e30;
  for (int pass = 0; pass < 2; ++pass) {
    const Outline& p = pass == 0 ? a : b;
    const Outline& q = pass == 0 ? b : a;
    for (const auto& v : p)
      for (size_t i = 0; i < q.size(); ++i) d = std::min(d, segment_distance(v, q[i], q[(i + 1) % q.size()]));
  }
  return d;
}

Outline moved(const Outline& o, const Eigen::Vector2d& by) {
  Outline out = o;
  for (auto& v : out) v += by;
  return out;
}

bool inside_disc(const Outline& o, const Eigen::Vector2d& centre, double radius) {
  return std::all_of(o.begin(), o.end(), [&](const Eigen::Vector2d& v) { return (v - centre).norm() <= radius; });
}

}  // namespace

double footprint_gap(const PlacedObject& a, const PlacedObject& b) { return outline_gap(footprint(a), footprint(b)); }

TriangleMesh scene_mesh(const std::vector<PlacedObject>& objects) {
  TriangleMesh out;
  for (const PlacedObject& p : objects) append_mesh(out, transformed(p.object.mesh, p.world_from_object));
  return out;
}

std::vector<PlacedObject> lay_out_scene(const std::vector<SimObject>& objects, unsigned seed,
                                        const SceneLayoutSettings& s) {
  std::mt19937 rng(seed * 7919u + 17u);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double radius = s.disc_mm / 2;
  // Each object's resting pose (object_pose's random one: a stable orientation and a yaw) with
  // its footprint centred on the origin, and how far the footprint reaches from its centre.
  std::vector<PlacedObject> centred;
  std::vector<Outline> shapes;
  std::vector<double> reach;
  for (size_t k = 0; k < objects.size(); ++k) {
    PlacedObject p{objects[k], object_pose(objects[k].mesh, PoseKind::Random, seed * 131u + unsigned(k) * 17u + 1u)};
    Outline o = footprint(p);
    Eigen::Vector2d mid = Eigen::Vector2d::Zero();
    for (const auto& v : o) mid += v;
    mid /= double(o.size());
    p.world_from_object.topRightCorner<2, 1>() -= mid;
    o = moved(o, -mid);
    double r = 0;
    for (const auto& v : o) r = std::max(r, v.norm());
    if (r > radius)
      throw InputError("--objects", objects[k].name + " (" + std::to_string(int(2 * r)) +
                       " mm across) does not fit the " + std::to_string(int(s.disc_mm)) + " mm disc");
    centred.push_back(std::move(p));
    shapes.push_back(std::move(o));
    reach.push_back(r);
  }
  // The largest first, each at a random place clear of those already down; a round in which one
  // finds no place starts again (50 rounds of 500 tries each).
  std::vector<size_t> order(objects.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return reach[a] > reach[b]; });
  std::vector<PlacedObject> placed;
  std::vector<Outline> outlines;
  bool laid_out = false;
  for (int round = 0; round < 50 && !laid_out; ++round) {
    placed = centred;
    outlines = shapes;
    std::vector<size_t> down;
    laid_out = true;
    for (size_t k : order) {
      bool fits = false;
      for (int attempt = 0; attempt < 500 && !fits; ++attempt) {
        const double r = (radius - reach[k]) * std::sqrt(u01(rng)), a = 2 * std::numbers::pi * u01(rng);
        const Eigen::Vector2d at = Eigen::Vector2d(r * std::cos(a), r * std::sin(a)) + s.centre;
        const Outline there = moved(shapes[k], at);
        fits = std::all_of(down.begin(), down.end(),
                           [&](size_t other) { return outline_gap(there, outlines[other]) >= s.min_gap_mm; });
        if (fits) {
          placed[k].world_from_object.topRightCorner<2, 1>() += at;
          outlines[k] = there;
          down.push_back(k);
        }
      }
      if (!fits) {
        laid_out = false;
        break;
      }
    }
  }
  if (!laid_out)
    throw InputError("--objects", "no layout of these " + std::to_string(objects.size()) + " objects keeps " +
                                      std::to_string(int(s.min_gap_mm)) + " mm between them in the " +
                                      std::to_string(int(s.disc_mm)) + " mm disc");
  // In a share of the scenes one object is slid towards another until they touch (the bisection
  // stops within 0.05 mm): the first pair, in order, for which that brings it near no third object
  // and keeps it in the disc.
  if (placed.size() >= 2 && u01(rng) < s.touching_share) {
    auto centre = [](const Outline& o) {
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (const auto& v : o) c += v;
      return Eigen::Vector2d(c / double(o.size()));
    };
    bool slid_one = false;
    for (size_t m = 1; m < placed.size() && !slid_one; ++m)
      for (size_t t = 0; t < m && !slid_one; ++t) {
        const Eigen::Vector2d path = centre(outlines[t]) - centre(outlines[m]);
        double lo = 0, hi = 1;  // lo: apart; hi: overlapping
        for (int i = 0; i < 40 && (hi - lo) * path.norm() > 0.05; ++i) {
          const double mid = 0.5 * (lo + hi);
          (separation(moved(outlines[m], mid * path), outlines[t]) > 0 ? lo : hi) = mid;
        }
        const Outline slid = moved(outlines[m], lo * path);
        bool ok = inside_disc(slid, s.centre, radius);
        for (size_t k = 0; k < outlines.size() && ok; ++k)
          if (k != m && k != t) ok = outline_gap(slid, outlines[k]) >= s.min_gap_mm;
        if (ok) {
          placed[m].world_from_object.topRightCorner<2, 1>() += lo * path;
          outlines[m] = slid;
          slid_one = true;
        }
      }
  }
  if (s.settle) {
    std::vector<PhysicsBody> bodies;
    for (const PlacedObject& p : placed) bodies.push_back({&p.object, p.world_from_object});
    const std::vector<Pose> settled = settle_with_physics(bodies);
    for (size_t k = 0; k < placed.size(); ++k) placed[k].world_from_object = settled[k];
  }
  return placed;
}

}  // namespace beamgrasp::sim
