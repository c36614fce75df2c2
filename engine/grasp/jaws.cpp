// The jaws: their boxes, their waypoints, whether their open fingers clear the table and the model
// on the way in, and whether two contacts hold (force closure); the rejections' wording.
#include <algorithm>
#include <cmath>

#include "engine/grasp/grasp.hpp"
#include "engine/grasp/pad_grasps.hpp"

namespace beamgrasp {

namespace {

bool box_contains(const Box& b, const Eigen::Vector3d& p) {
  return ((p - b.centre).cwiseAbs() - b.half).maxCoeff() <= 0;
}

}  // namespace

// The fingers, open, along the approach from the approach waypoint to the grasp: clear of the
// table and of the model.
std::optional<RejectReason> approach_blocked(const TriangleMesh& model, const Pose& grasp_pose, const Gripper& g,
                                             const PlanSettings& s) {
  const auto boxes = finger_boxes(g, g.max_opening);
  const int steps = 12;
  // The approach only slides the boxes along the tool's z (by up to approach_offset), so a vertex
  // can enter box b only if, in the grasp's tool frame, it lies within b's x and y extents and the
  // z range the slide sweeps (1e-6 mm slack for the rounding of the per-step transforms). Those
  // vertices are tested exactly as before, step by step; the others never can be.
  const Pose tool_from_grasp_world = rigid_inverse(grasp_pose);
  std::vector<std::vector<size_t>> candidates(boxes.size());
  for (size_t k = 0; k < model.vertices.size(); ++k) {
    const Eigen::Vector3d q = transform_point(tool_from_grasp_world, model.vertices[k]);
    for (size_t bi = 0; bi < boxes.size(); ++bi) {
      const Box& b = boxes[bi];
      const Eigen::Vector3d d = q - b.centre;
      if (std::abs(d.x()) <= b.half.x() + 1e-6 && std::abs(d.y()) <= b.half.y() + 1e-6 &&
          d.z() <= b.half.z() + 1e-6 && d.z() >= -b.half.z() - std::abs(s.approach_offset) - 1e-6)
        candidates[bi].push_back(k);
    }
  }
  for (int i = 0; i <= steps; ++i) {
    const double back = s.approach_offset * double(steps - i) / steps;
    const Pose pose = grasp_pose * make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -back));
    const Pose tool_from_world = rigid_inverse(pose);
    for (size_t bi = 0; bi < boxes.size(); ++bi) {
      const Box& b = boxes[bi];
      for (int c = 0; c < 8; ++c) {
        if (transform_point(pose, corner(b, c)).z() < table_margin(s)) return RejectReason::FingersHitTable;
      }
      for (size_t k : candidates[bi])
        if (box_contains(b, transform_point(tool_from_world, model.vertices[k]))) return RejectReason::FingersHitObject;
    }
  }
  return std::nullopt;
}

const char* rejection_text(RejectReason reason) {
  switch (reason) {
    case RejectReason::SmallCommonArea: return "common projected area too small";
    case RejectReason::SteepClosingAxis: return "closing axis too steep to approach from above";
    case RejectReason::ClosingLineMissesPatch: return "closing line misses a patch";
    case RejectReason::LittlePatchUnderPads: return "too little of a patch under the pads";
    case RejectReason::WiderThanOpening: return "wider than the gripper opening";
    case RejectReason::ContactsOutOfOrder: return "contacts out of order along the closing axis";
    case RejectReason::NoForceClosure: return "no force closure";
    case RejectReason::FingersHitTable: return "fingers hit the table";
    case RejectReason::FingersHitObject: return "fingers hit the object";
    case RejectReason::PadsMeetElsewhere: return "the pads meet the model elsewhere first";
    case RejectReason::NeighbourInTheWay: return "the fingers meet a neighbour";
  }
  return "";
}

bool two_contact_force_closure(const Eigen::Vector3d& p0, const Eigen::Vector3d& n0, const Eigen::Vector3d& p1,
                               const Eigen::Vector3d& n1, double mu) {
  const Eigen::Vector3d line = p1 - p0;
  if (line.norm() < 1e-9) return false;
  const Eigen::Vector3d l = line.normalized();
  const double cos_cone = std::cos(std::atan(mu));
  // The inward normal at p0 is -n0; the line from p0 to p1 must lie in its cone, and vice versa.
  return (-n0).dot(l) >= cos_cone && (-n1).dot(-l) >= cos_cone;
}

std::vector<Box> finger_boxes(const Gripper& g, double opening) {
  std::vector<Box> boxes;
  for (int side : {-1, 1}) {
    Box b;
    b.centre = Eigen::Vector3d(0, side * (opening / 2 + g.finger_thickness / 2), -g.finger_length / 2);
    b.half = Eigen::Vector3d(g.jaw_width / 2, g.finger_thickness / 2, g.finger_length / 2);
    boxes.push_back(b);
  }
  return boxes;
}

double opening_on_approach(const Grasp& g, const Gripper& gripper) {
  return g.approach_opening > 0 ? std::min(g.approach_opening, gripper.max_opening) : gripper.max_opening;
}

std::vector<Waypoint> grasp_waypoints(const Grasp& g, const Gripper& gripper, const PlanSettings& s) {
  const Pose approach = g.world_from_tool * make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -s.approach_offset));
  Pose lift = g.world_from_tool;
  lift(2, 3) += s.lift_height;
  const double open = opening_on_approach(g, gripper);
  return {{"approach", approach, open}, {"grasp", g.world_from_tool, open},
          {"lift", lift, g.width}};
}

}  // namespace beamgrasp
