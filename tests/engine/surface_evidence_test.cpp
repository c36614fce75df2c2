// What the model's surface rests on (engine/observe/surface_evidence.hpp), on the bundled captures: the
// top the laser swept is observed, the sides are bounded by the silhouettes, the bottom on the
// table is neither; and the evidence reaches grasp.json through each pad.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/grasp/patches.hpp"
#include "engine/observe/surface_evidence.hpp"
#include "io/capture_io.hpp"

using namespace beamgrasp;

namespace {

struct Judged {
  explicit Judged(const std::string& name)
      : capture(io::read_capture(std::filesystem::path(BEAMGRASP_SOURCE_DIR) / "datasets" / name)),
        model(build_model(capture, {})) {
    EvidenceSettings s;
    s.beam_size = model.beams.beam_size;
    evidence = surface_evidence(model.mesh, capture, model.silhouettes, model.laser, s);
  }
  Capture capture;
  ModelResult model;
  SurfaceEvidence evidence;
};

// Area shares of the facets `keep` selects.
template <class Keep>
EvidenceShares shares_where(const Judged& j, Keep keep) {
  const Facets f = facet_geometry(j.model.mesh);
  EvidenceShares s;
  for (size_t t = 0; t < f.area.size(); ++t) {
    if (!keep(f.normal[t], f.centroid[t])) continue;
    s.area += f.area[t];
    const Evidence e = j.evidence.facets[t];
    (e == Evidence::Laser ? s.laser : e == Evidence::Silhouette ? s.silhouette : s.none) += f.area[t];
  }
  s.laser /= s.area;
  s.silhouette /= s.area;
  s.none /= s.area;
  return s;
}

}  // namespace

TEST(SurfaceEvidence, TheNutsTopIsObservedItsSidesBoundedItsBottomNeither) {
  const Judged j("hexnut-flat");
  const EvidenceShares top = shares_where(j, [](const Eigen::Vector3d& n, const Eigen::Vector3d& c) {
    return n.z() > 0.9 && c.z() > 5;
  });
  const EvidenceShares sides = shares_where(j, [](const Eigen::Vector3d& n, const Eigen::Vector3d&) {
    return std::abs(n.z()) < 0.3;
  });
  const EvidenceShares bottom = shares_where(j, [](const Eigen::Vector3d& n, const Eigen::Vector3d& c) {
    return n.z() < -0.9 && c.z() < 1;
  });
  std::printf("top laser %.2f sil %.2f none %.2f; sides laser %.2f sil %.2f none %.2f; bottom laser %.2f sil %.2f "
              "none %.2f\n",
              top.laser, top.silhouette, top.none, sides.laser, sides.silhouette, sides.none, bottom.laser,
              bottom.silhouette, bottom.none);
  EXPECT_GT(top.laser, 0.7);
  EXPECT_GT(sides.laser + sides.silhouette, 0.9);
  EXPECT_GT(sides.silhouette, sides.laser);
  EXPECT_EQ(bottom.laser, 0.0);
  EXPECT_GT(bottom.none, 0.8);
  const double sum = j.evidence.whole.laser + j.evidence.whole.silhouette + j.evidence.whole.none;
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(SurfaceEvidence, EachPadOfThePlannedGraspSaysWhatItRestsOn) {
  const Judged j("bracket-flat");
  const PlanResult plan = plan_grasp(j.model.mesh, Gripper{}, PlanSettings{});
  ASSERT_FALSE(plan.grasps.empty());
  EvidenceSettings s;
  s.beam_size = j.model.beams.beam_size;
  const SurfaceEvidence on_plan = surface_evidence(plan.surface, j.capture, j.model.silhouettes, j.model.laser, s);
  const auto pads = grasp_evidence(plan.surface, on_plan, plan.grasps, Gripper{});
  ASSERT_EQ(pads.size(), plan.grasps.size());
  for (const auto& pair : pads)
    for (const EvidenceShares& pad : pair) {
      // A pad covers surface (a 20 x 20 mm pad: some hundreds of mm^2), and the shares are of it.
      EXPECT_GT(pad.area, 50.0);
      EXPECT_NEAR(pad.laser + pad.silhouette + pad.none, 1.0, 1e-9);
    }
  // Without laser points nothing is observed.
  const SurfaceEvidence no_laser = surface_evidence(plan.surface, j.capture, j.model.silhouettes, LaserSurface{}, s);
  EXPECT_EQ(no_laser.whole.laser, 0.0);
  EXPECT_GT(no_laser.whole.silhouette, on_plan.whole.silhouette);
}

// The unobserved volume: the lattice counts the model's volume; the part nearest the nut's top
// (laser-observed) and its bottom (on the table) is not unobserved, the part nearest its sides
// (only bounded by silhouettes) is; without the laser, everything off the table is.
TEST(SurfaceEvidence, TheUnobservedVolumeIsTheInsideNearestUnobservedSurface) {
  const Judged j("hexnut-flat");
  const UnobservedVolume v = unobserved_volume(j.model.mesh, j.evidence, 1.0);
  const double mesh_mm3 = mesh_volume(j.model.mesh);
  EXPECT_NEAR(v.volume_mm3, mesh_mm3, 0.05 * mesh_mm3);
  EXPECT_GT(v.unobserved_mm3, 0.3 * v.volume_mm3);
  EXPECT_LT(v.unobserved_mm3, 0.9 * v.volume_mm3);
  EvidenceSettings s;
  s.beam_size = j.model.beams.beam_size;
  const SurfaceEvidence no_laser = surface_evidence(j.model.mesh, j.capture, j.model.silhouettes, LaserSurface{}, s);
  const UnobservedVolume blind = unobserved_volume(j.model.mesh, no_laser, 1.0);
  EXPECT_GT(blind.unobserved_mm3, v.unobserved_mm3 + 0.1 * v.volume_mm3);
  EXPECT_EQ(blind.volume_mm3, v.volume_mm3);
}

// Ranking by observed surface (PlanSettings::observed_weight): every facet observed scales every
// pair alike, so the plan is the paper's; only the second grasp's patches observed puts it first.
TEST(SurfaceEvidence, PairsOnObservedSurfaceRankFirst) {
  const Judged j("hexnut-flat");
  PlanSettings plain;
  plain.top_k = 3;
  const PlanResult base = plan_grasp(j.model.mesh, Gripper{}, plain);
  ASSERT_GE(base.grasps.size(), 2u);
  PlanSettings all = plain;
  all.observed_weight = 2.0;
  const std::vector<char> every(j.model.mesh.triangles.size(), 1);
  const PlanResult same = plan_grasp(j.model.mesh, Gripper{}, all, every);
  ASSERT_EQ(same.grasps.size(), base.grasps.size());
  for (size_t i = 0; i < base.grasps.size(); ++i)
    EXPECT_EQ(same.grasps[i].world_from_tool, base.grasps[i].world_from_tool);
  for (const Patch& p : same.patches) EXPECT_DOUBLE_EQ(p.laser_share, 1.0);

  PlanSettings second = plain;
  second.observed_weight = 2.0;
  std::vector<char> second_pads(j.model.mesh.triangles.size(), 0);
  const Grasp& g1 = base.grasps[1];
  for (const Contact& c : g1.contacts)
    for (int f : base.patches[size_t(c.patch)].facets) second_pads[size_t(f)] = 1;
  const PlanResult moved = plan_grasp(j.model.mesh, Gripper{}, second, second_pads);
  ASSERT_FALSE(moved.grasps.empty());
  EXPECT_EQ(moved.grasps[0].contacts[0].patch, g1.contacts[0].patch);
  EXPECT_EQ(moved.grasps[0].contacts[1].patch, g1.contacts[1].patch);
}
