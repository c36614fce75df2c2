// The common projected area (III.B step 8): the grid-binned search equals the sweep (the
// specification) bit for bit on every anti-parallel pair of the bundled captures' patches, at 2 and
// 1 mm beams; both give the exact overlap of two finely triangulated squares facing each other.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "engine/grasp/common_area.hpp"
#include "engine/model/model_pipeline.hpp"
#include "io/capture_io.hpp"

using namespace beamgrasp;

namespace {

// An n x n grid of squares of side `cell` in the plane z, its corner at (x0, y0), each square two
// triangles, the diagonal alternating; facing +z or -z.
void add_square(TriangleMesh& m, Patch& p, double x0, double y0, double z, int n, double cell, bool up) {
  const int base = int(m.vertices.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.emplace_back(x0 + i * cell, y0 + j * cell, z);
  auto v = [&](int i, int j) { return base + j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3i t1, t2;
      if ((i + j) % 2 == 0) {
        t1 = {v(i, j), v(i + 1, j), v(i + 1, j + 1)};
        t2 = {v(i, j), v(i + 1, j + 1), v(i, j + 1)};
      } else {
        t1 = {v(i, j), v(i + 1, j), v(i, j + 1)};
        t2 = {v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)};
      }
      if (!up) {
        std::swap(t1[1], t1[2]);
        std::swap(t2[1], t2[2]);
      }
      for (const auto& t : {t1, t2}) {
        p.facets.push_back(int(m.triangles.size()));
        m.triangles.push_back(t);
      }
    }
}

}  // namespace

TEST(CommonArea, TwoSquaresFacingEachOtherOverlapExactly) {
  // 30 mm squares of 1.5 mm cells, 10 mm apart, the upper one shifted by (3, 4.5) and cut on a
  // grid of another size: the overlap is 27 x 25.5.
  TriangleMesh m;
  Patch lower, upper;
  add_square(m, lower, 0, 0, 0, 20, 1.5, false);
  add_square(m, upper, 3, 4.5, 10, 24, 1.25, true);
  const Eigen::Vector3d axis(0, 0, 1);
  EXPECT_NEAR(common_projected_area_ref(m, lower, upper, axis), 27.0 * 25.5, 1e-9);
  EXPECT_EQ(common_projected_area(m, lower, upper, axis), common_projected_area_ref(m, lower, upper, axis));
  EXPECT_EQ(common_projected_area(m, upper, lower, axis), common_projected_area_ref(m, upper, lower, axis));
  // Moved clear of each other: nothing in common.
  Patch apart;
  add_square(m, apart, 40, 0, 10, 4, 1.0, true);
  EXPECT_EQ(common_projected_area(m, lower, apart, axis), 0.0);
}

TEST(CommonArea, TheGridEqualsTheSweepOnEveryPairOfTheBundledCaptures) {
  const std::filesystem::path root = std::filesystem::path(BEAMGRASP_SOURCE_DIR) / "datasets";
  const double cos_par = std::cos(15.0 * std::numbers::pi / 180.0);
  int pairs = 0, overlapping = 0;
  for (const char* name : {"hexnut-flat", "hexnut-tilted", "bracket-flat", "bracket-tilted"})
    for (double beam : {2.0, 1.0}) {
      if (beam == 1.0 && std::string(name) != "bracket-tilted") continue;
      ModelSettings ms;
      ms.beam_size = beam;
      const ModelResult model = build_model(io::read_capture(root / name), ms);
      const TriangleMesh surface = smooth_surface(model.mesh, PatchSettings{}.smoothing_iterations);
      const Facets facets = facet_geometry(surface);
      std::vector<int> labels;
      const std::vector<Patch> patches = make_patches(facets, labels, group_facets(surface, facets, {}, labels));
      for (size_t i = 0; i < patches.size(); ++i)
        for (size_t j = i + 1; j < patches.size(); ++j) {
          if (patches[i].area < 25 || patches[j].area < 25 || patches[i].normal.dot(patches[j].normal) > -cos_par)
            continue;
          const Eigen::Vector3d y = (patches[j].normal - patches[i].normal).normalized();
          const double ref = common_projected_area_ref(surface, patches[i], patches[j], y);
          ASSERT_EQ(common_projected_area(surface, patches[i], patches[j], y), ref) << name << " " << i << "-" << j;
          ++pairs;
          overlapping += ref > 10.0;
        }
    }
  EXPECT_GT(pairs, 40);
  EXPECT_GT(overlapping, 10);
}
