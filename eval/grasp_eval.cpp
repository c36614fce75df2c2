#include "eval/grasp_eval.hpp"

#include <algorithm>
#include <vector>

#include "engine/core/raycast.hpp"

namespace beamgrasp {

GraspTruthCheck check_grasp_on_truth(const Grasp& g, const Gripper& gripper, const TriangleMesh& truth,
                                     double friction) {
  RayScene scene;
  scene.add_mesh(truth, 1);
  scene.commit();
  GraspTruthCheck c;
  const Pose& T = g.world_from_tool;
  const Eigen::Vector3d y = rotate_vector(T, Eigen::Vector3d::UnitY());
  // The jaws open as far as they do on the way in (fully, or to a preshaped gap).
  const double open = opening_on_approach(g, gripper);
  const double half = open / 2;
  // Each jaw closes from open until its pad first meets the object: rays from a grid on the
  // pad's face, the nearest hit wins.
  double travel[2];
  // Some point of the open pad lies inside the object: looking outward from it, the first surface
  // is left, not entered. (A closing ray whose first hit is an exit implies it too, so that is not
  // tested apart; the outward ray also catches a pad inside material around an inner solid.)
  bool pad_inside[2];
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;  // jaw 0 sits at -y and closes along +y
    const Eigen::Vector3d dir = -sign * y;
    travel[side] = 1e30;
    pad_inside[side] = false;
    for (int i = 0; i <= 6; ++i)
      for (int k = 0; k <= 6; ++k) {
        const Eigen::Vector3d pad(-gripper.jaw_width / 2 + gripper.jaw_width * i / 6.0, sign * half,
                                  -gripper.jaw_length * k / 6.0);
        const RayHit h = scene.intersect(transform_point(T, pad), dir, 0.0, open);
        if (h.hit && h.t < travel[side]) travel[side] = h.t;
        const RayHit out = scene.intersect(transform_point(T, pad), -dir, 0.0, 1e4);
        if (out.hit && out.normal.dot(-dir) > 0) pad_inside[side] = true;
      }
  }
  c.both_touch = travel[0] < 1e29 && travel[1] < 1e29;
  if (c.both_touch) {
    // The jaws stop where they first touch: the true width is what is left of the opening.
    c.true_width = open - travel[0] - travel[1];
    // Within the opening: the object fits between the open jaws (neither open pad starts inside
    // it, which the width alone cannot show: travel >= 0 keeps it under max_opening) and the
    // jaws meet it before they meet each other.
    c.within_opening = c.true_width > 0 && !pad_inside[0] && !pad_inside[1];
  }
  if (c.both_touch) {
    // Force closure on the closing line through the pads' middle column, at the heights where the
    // pads squeeze: where the object is widest along the closing axis, within kSqueezeMm (the jaws
    // stop on its widest section and touch nothing narrower). The first height from the tip where
    // both rays hit was used before; on a low part propped 18 degrees it met the tilted bottom face
    // below the side's edge, and said "no force closure" of grasps the physics judge held.
    constexpr double kSqueezeMm = 0.5;
    struct Row {
      double width;
      bool closure;
    };
    std::vector<Row> rows;
    for (int k = 0; k <= 8; ++k) {
      const Eigen::Vector3d mid = transform_point(T, Eigen::Vector3d(0, 0, -gripper.jaw_length * k / 8.0));
      const RayHit h0 = scene.intersect(mid - half * y, y, 0.0, open);
      const RayHit h1 = scene.intersect(mid + half * y, -y, 0.0, open);
      if (!h0.hit || !h1.hit) continue;
      rows.push_back({open - h0.t - h1.t, two_contact_force_closure(mid - half * y + h0.t * y, h0.normal,
                                                                    mid + half * y - h1.t * y, h1.normal, friction)});
    }
    double widest = -1e30;
    for (const Row& r : rows) widest = std::max(widest, r.width);
    for (const Row& r : rows) c.force_closure |= r.closure && r.width >= widest - kSqueezeMm;
  }
  c.lowest_finger_mm = 1e30;
  for (const Box& b : finger_boxes(gripper, open))
    for (int k = 0; k < 8; ++k) c.lowest_finger_mm = std::min(c.lowest_finger_mm, transform_point(T, corner(b, k)).z());
  c.clears_table = c.lowest_finger_mm >= 0;
  return c;
}

std::string describe(const GraspTruthCheck& c) {
  if (c.pass()) return "held";
  std::string s;
  auto add = [&](bool ok, const char* what) {
    if (!ok) s += (s.empty() ? "" : ", ") + std::string(what);
  };
  add(c.both_touch, "a jaw meets nothing");
  add(c.within_opening, "not within the opening");
  add(c.force_closure, "no force closure");
  add(c.clears_table, "fingers below the table");
  return s;
}

}  // namespace beamgrasp
