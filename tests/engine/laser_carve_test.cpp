// The laser evidence's culling grid changes no answer: on bundled captures, a point is proven empty
// through its cell's frames exactly when some frame proves it empty, at random points of the
// workspace and at points along the lines of sight and light paths (where the proofs hold).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "eval/evaluate.hpp"
#include "engine/laser/laser.hpp"
#include "engine/laser/laser_carve.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/core/raycast.hpp"
#include "io/mesh_io.hpp"
#include "io/capture_io.hpp"
#include "kernels/dispatch.hpp"

using namespace beamgrasp;

TEST(LaserEvidence, CullingGridGivesTheAnswerOfTestingEveryFrame) {
  for (const char* name : {"bracket-tilted", "hexnut-flat"}) {
    const Capture c = io::read_capture(std::string(BEAMGRASP_SOURCE_DIR) + "/datasets/" + name);
    const LaserSurface lit = extract_laser_surface(c);
    const LaserEvidence ev = gather_laser_evidence(c, lit);
    ASSERT_FALSE(ev.frames.empty());
    const LaserCarveSettings s;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1), jitter(-1.5, 1.5);
    std::uniform_int_distribution<size_t> pick(0, lit.surface.size() - 1);
    int proven = 0, tested = 0;
    auto check = [&](const Eigen::Vector3d& p) {
      const bool ref = laser_proves_empty_ref(ev, s, p);
      ASSERT_EQ(laser_proves_empty(ev, s, p), ref) << name << " at " << p.transpose();
      proven += ref;
      ++tested;
    };
    const Eigen::Vector3d lo = c.workspace.min, span = c.workspace.max - c.workspace.min;
    for (int i = 0; i < 4000; ++i) check(lo + span.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))));
    for (int i = 0; i < 4000; ++i) {
      const LaserPoint& p = lit.surface[pick(rng)];
      const LaserEvidence::Frame& f = ev.frames[size_t(p.frame)];
      const Eigen::Vector3d apex = i % 2 && f.has_light ? f.light_origin : f.centre;
      // Mostly within 40 mm of the lit point, where the workspace is.
      const double t = 40.0 * u(rng) / (apex - p.world).norm();
      check(p.world + t * (apex - p.world) + Eigen::Vector3d(jitter(rng), jitter(rng), 0.1 * jitter(rng)));
    }
    EXPECT_GT(proven, tested / 10) << name;  // the proofs do hold at many of these points
  }
}

// The carving by the laser, its proofs batched per culling cell and projected by each kernel
// variant, gives every variant the same beams, and keeps exactly the lattice points no frame
// proves empty (away from the refined ends, which bisection moves by less than a lattice step).
TEST(LaserCarve, KeepsWhatNoFrameProvesEmptyWithEveryVariant) {
  const Capture c = io::read_capture(std::string(BEAMGRASP_SOURCE_DIR) + "/datasets/bracket-tilted");
  const ModelResult m = build_model(c, {});
  const LaserEvidence ev = gather_laser_evidence(c, m.laser);
  const kernels::KernelSet* sets;
  const int nsets = kernels::supported_kernel_sets(&sets);
  std::vector<BeamData> carved;
  for (int k = 0; k < nsets; ++k) {
    LaserCarveSettings s;
    s.kernels = &sets[k];
    BeamData d = m.silhouette_only.with_room();
    laser_carve(m.beams, ev, s, d);
    carved.push_back(d);
  }
  const BeamData& d = carved.back();  // the reference is listed last
  for (int k = 0; k + 1 < nsets; ++k) {
    ASSERT_EQ(carved[size_t(k)].count, d.count) << sets[k].name;
    for (int b = 0; b < m.beams.beam_count(); ++b)
      ASSERT_TRUE(std::equal(d.of(b), d.of(b) + 2 * d.count[b], carved[size_t(k)].of(b))) << sets[k].name << " beam " << b;
  }
  const LaserCarveSettings s;
  int kept = 0, proven = 0;
  for (int b = 0; b < m.beams.beam_count(); b += 3) {
    if (m.silhouette_only.count[b] == 0) continue;
    const kernels::BeamLine l = m.beams.line(b);
    auto near_an_end = [&](double x) {
      for (int i = 0; i < 2 * d.count[b]; ++i)
        if (std::abs(d.of(b)[i] - x) <= l.lattice_step) return true;
      return false;
    };
    for (long i = 0; l.lattice_origin + double(i) * l.lattice_step < m.beams.axis_hi(b); ++i) {
      const double x = l.lattice_origin + double(i) * l.lattice_step;
      if (!m.silhouette_only.contains(b, x) || near_an_end(x)) continue;
      Eigen::Vector3d p(l.origin[0], l.origin[1], l.origin[2]);
      p[l.axis] = x;
      const bool empty = laser_proves_empty_ref(ev, s, p);
      ASSERT_EQ(d.contains(b, x), !empty) << "beam " << b << " at " << x;
      (empty ? proven : kept)++;
    }
  }
  EXPECT_GT(kept, 1000);
  EXPECT_GT(proven, 1000);
}

// The proofs tested as frames arrive: in any batches and any order they carve the beams exactly as
// every frame proven at once (laser_carve), and a batch of frames costs tests in proportion to its
// share of the sweep, so the last frame of a sweep leaves little to do.
TEST(LaserProofs, FramesProvenInAnyBatchesAndOrderCarveAsAllAtOnce) {
  const Capture c = io::read_capture(std::string(BEAMGRASP_SOURCE_DIR) + "/datasets/bracket-tilted");
  const ModelResult m = build_model(c, {});
  const LaserEvidence ev = gather_laser_evidence(c, m.laser);
  const LaserCarveSettings s;
  BeamData all = m.silhouette_only.with_room();
  const int changed = laser_carve(m.beams, ev, s, all);
  EXPECT_GT(changed, 100);
  std::vector<int> order(ev.frames.size());
  for (size_t f = 0; f < order.size(); ++f) order[f] = int(f);
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
    LaserProofs proofs(m.beams, m.silhouette_only);
    long tests = 0, last_tests = 0;
    for (size_t a = 0; a < order.size();) {
      const size_t z = std::min(order.size(), a + 1 + rng() % 9);
      last_tests = proofs.prove(m.beams, ev, s, std::vector<int>(order.begin() + long(a), order.begin() + long(z)));
      tests += last_tests;
      a = z;
    }
    BeamData d = m.silhouette_only.with_room();
    EXPECT_EQ(proofs.carve(m.beams, ev, s, d), changed) << "seed " << seed;
    ASSERT_EQ(d.count, all.count) << "seed " << seed;
    for (int b = 0; b < m.beams.beam_count(); ++b)
      ASSERT_TRUE(std::equal(all.of(b), all.of(b) + 2 * all.count[b], d.of(b))) << "seed " << seed << " beam " << b;
    EXPECT_GT(tests, 100000);
  }
  // One frame of the sweep, proven alone after the rest: a small share of the tests.
  LaserProofs proofs(m.beams, m.silhouette_only);
  std::vector<int> rest(ev.frames.size() - 1);
  for (size_t f = 0; f < rest.size(); ++f) rest[f] = int(f);
  const long before = proofs.prove(m.beams, ev, s, rest);
  const long last = proofs.prove(m.beams, ev, s, {int(rest.size())});
  EXPECT_LT(last * 20, before) << last << " tests for the last frame, " << before << " for the rest";
}

// Between two sheets the laser proves empty only what both sheets' light proves on either side:
// the space just above a lit flat top goes (the nut's top stood a beam, 2 mm, too high before), and
// no point inside the true object, 0.6 mm or more from its surface, is ever proven empty.
TEST(LaserCarve, BetweenSheetsCarvesAboveALitTopAndNeverInsideTheObject) {
  for (const char* name : {"hexnut-flat", "bracket-tilted"}) {
    const auto dir = std::filesystem::path(BEAMGRASP_SOURCE_DIR) / "datasets" / name;
    const Capture c = io::read_capture(dir);
    const ModelResult m = build_model(c, {});
    const TriangleMesh truth = transformed(io::read_mesh(dir / c.truth->mesh_file), c.truth->world_from_object);
    const ModelAccuracy acc = evaluate_model(m.beams, m.combined, m.mesh, truth);
    EXPECT_LT(acc.top_rms, std::string(name) == "hexnut-flat" ? 0.6 : 2.0) << name;
    const LaserEvidence ev = gather_laser_evidence(c, m.laser);
    const LaserCarveSettings s;
    RayScene scene;
    scene.add_mesh(truth, 0);
    scene.commit();
    Eigen::Vector3d lo, hi;
    mesh_bounds(truth, lo, hi);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    int deep = 0;
    for (int i = 0; i < 20000 && deep < 3000; ++i) {
      const Eigen::Vector3d p = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      bool inside = scene.inside(p);
      for (int k = 0; k < 6 && inside; ++k) inside = scene.inside(p + 0.6 * (k % 2 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(k / 2));
      if (!inside) continue;
      ++deep;
      ASSERT_FALSE(laser_proves_empty_ref(ev, s, p)) << name << " at " << p.transpose();
    }
    EXPECT_GT(deep, 500) << name;
  }
}
