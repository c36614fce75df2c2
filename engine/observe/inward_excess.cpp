#include "engine/observe/inward_excess.hpp"

#include <algorithm>

namespace beamgrasp {

namespace {

// The patch's extent across the jaw (tool x) and along the approach (tool z): the larger.
double patch_extent(const TriangleMesh& surface, const Patch& patch, const Pose& world_from_tool) {
  const Pose tool_from_world = rigid_inverse(world_from_tool);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = -lo;
  for (int f : patch.facets)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = transform_point(tool_from_world, surface.vertices[size_t(surface.triangles[size_t(f)][k])]);
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
  if (patch.facets.empty()) return 0;
  return std::max(hi.x() - lo.x(), hi.z() - lo.z());
}

}  // namespace

void state_inward_excess(std::vector<Grasp>& grasps, const PlanResult& plan, const LaserSurface& laser,
                         const EvidenceSettings& evidence, const Gripper& gripper, const InwardExcessSettings& s) {
  if (grasps.empty()) return;
  const Facets facets = facet_geometry(plan.surface);
  // The facets under every pad, tested against the laser points in one pass (one index of them).
  std::vector<std::vector<int>> under;
  std::vector<int> all;
  for (const Grasp& g : grasps)
    for (int side = 0; side < 2; ++side) {
      under.push_back(pad_facets(facets, g, gripper, side));
      all.insert(all.end(), under.back().begin(), under.back().end());
    }
  const std::vector<char> seen = laser_observes(facets, all, laser, evidence);
  size_t next = 0, pad = 0;
  for (Grasp& g : grasps)
    for (int side = 0; side < 2; ++side, ++pad) {
      double area = 0, observed = 0;
      for (int f : under[pad]) {
        area += facets.area[size_t(f)];
        if (seen[next++]) observed += facets.area[size_t(f)];
      }
      const double laser_share = area > 0 ? observed / area : 0;
      // A grasp found by closing the pads on the model has no patch: its face is the pad's.
      const int patch = g.contacts[side].patch;
      const double extent = patch >= 0 && size_t(patch) < plan.patches.size()
                                ? patch_extent(plan.surface, plan.patches[size_t(patch)], g.world_from_tool)
                                : std::max(gripper.jaw_width, gripper.jaw_length);
      g.inward_excess[side] = std::min(s.largest_mm, (1 - laser_share) * s.excess_per_mm * extent);
    }
}

}  // namespace beamgrasp
