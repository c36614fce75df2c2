// Modelling on the bundled captures: the model contains the truth, views and the laser only ever
// remove material, the nut's hole is carved.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "engine/silhouette/centering.hpp"
#include "base/error.hpp"
#include "eval/evaluate.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/core/raycast.hpp"
#include "engine/core/reprojection.hpp"
#include "engine/carve/view_contour.hpp"
#include "engine/model/model_mesh.hpp"
#include "io/capture_io.hpp"
#include "io/mesh_io.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/capture_renderer.hpp"

using namespace beamgrasp;

namespace {

std::filesystem::path dataset(const std::string& name) {
  return std::filesystem::path(BEAMGRASP_SOURCE_DIR) / "datasets" / name;
}

TriangleMesh truth_of(const std::filesystem::path& dir, const Capture& c) {
  return transformed(io::read_mesh(dir / c.truth->mesh_file), c.truth->world_from_object);
}

// Every point of b's beams is in a's (per beam, interval containment).
bool beams_within(const BeamModel& m, const BeamData& inner, const BeamData& outer) {
  for (int b = 0; b < m.beam_count(); ++b)
    for (int i = 0; i < inner.count[b]; ++i) {
      const double lo = inner.of(b)[2 * i], hi = inner.of(b)[2 * i + 1];
      bool found = false;
      for (int j = 0; j < outer.count[b] && !found; ++j)
        found = lo >= outer.of(b)[2 * j] - 1e-12 && hi <= outer.of(b)[2 * j + 1] + 1e-12;
      if (!found) return false;
    }
  return true;
}

class BundledCapture : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(BundledCapture, ModelContainsTheTruthAndTheLaserOnlyRemoves) {
  const auto dir = dataset(GetParam());
  const Capture c = io::read_capture(dir);
  const ModelResult r = build_model(c, {});
  const TriangleMesh truth = truth_of(dir, c);
  const ModelAccuracy sil = evaluate_model(r.beams, r.silhouette_only, r.mesh, truth);
  const ModelAccuracy comb = evaluate_model(r.beams, r.combined, r.mesh, truth);
  EXPECT_GT(sil.true_nodes, 50);
  // The silhouettes are unbiased, not conservative: a node within a fraction of a pixel of the
  // surface may fall either side (a few in a thousand); the fat edge fill of --paper kept them all.
  // The contour carve is exact for the masks, without the lattice's 0.02 mm lean towards keeping:
  // 0.58% on the tilted bracket (0.5% with the lattice).
  EXPECT_LE(sil.missed_fraction, 0.008) << "silhouette model carved true points";
  EXPECT_LE(comb.missed_fraction, 0.008) << "combined model carved true points";
  EXPECT_TRUE(beams_within(r.beams, r.combined, r.silhouette_only));
  EXPECT_GE(comb.iou, sil.iou);
  EXPECT_TRUE(is_closed_manifold(r.mesh));
  EXPECT_GT(r.laser.surface.size(), 500u);
}

INSTANTIATE_TEST_SUITE_P(Datasets, BundledCapture,
                         ::testing::Values("hexnut-flat", "hexnut-tilted", "bracket-flat", "bracket-tilted"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (auto& ch : n) if (ch == '-') ch = '_';
                           return n;
                         });

TEST(Model, AddingViewsNeverGrowsTheModel) {
  Capture c = io::read_capture(dataset("bracket-tilted"));
  const ModelResult all = build_model(c, {});
  c.views.resize(5);
  c.laser.reset();
  const ModelResult fewer = build_model(c, {});
  // Without laser frames the model is the silhouette model, with a warning.
  EXPECT_TRUE(beams_within(fewer.beams, fewer.combined, fewer.silhouette_only) &&
              beams_within(fewer.beams, fewer.silhouette_only, fewer.combined));
  ASSERT_FALSE(fewer.warnings.empty());
  EXPECT_NE(fewer.warnings.back().find("no laser frames"), std::string::npos);
  EXPECT_TRUE(beams_within(all.beams, all.silhouette_only, fewer.silhouette_only));
  EXPECT_FALSE(beams_within(all.beams, fewer.silhouette_only, all.silhouette_only));
}


// A finished model keeps its beams compacted: room only for the most intervals a beam holds, the
// same intervals, and carving it again needs a with_room() copy (a compacted one has nowhere to
// put a split interval, so the carve refuses it rather than write past a beam's slots).
TEST(Model, TheFinishedModelsBeamsAreCompactedWithTheSameIntervals) {
  const Capture c = io::read_capture(dataset("hexnut-flat"));  // the nut's hole: two intervals a beam
  const ModelResult r = build_model(c, {});
  for (const BeamData* d : {&r.silhouette_only, &r.combined}) {
    const int most = *std::max_element(d->count.begin(), d->count.end());
    EXPECT_GE(most, 2);
    EXPECT_EQ(d->slots, most);
    EXPECT_EQ(d->intervals.size(), d->count.size() * size_t(most) * 2);
    const BeamData roomy = d->with_room();
    EXPECT_EQ(roomy.slots, BeamData::kMaxIntervals);
    EXPECT_TRUE(beams_within(r.beams, roomy, *d) && beams_within(r.beams, *d, roomy));
    EXPECT_EQ(roomy.compacted().intervals, d->intervals);
  }
  BeamData compact = r.silhouette_only;
  const ViewContour vc =
      view_contour(c.camera_of(c.views[0]), c.views[0].camera_from_world, r.silhouettes[0].mask, c.outside_image, r.beams, 1.0);
  EXPECT_THROW(carve_view_contour(r.beams, vc, CarveSettings{}, compact), std::logic_error);
  BeamData roomy = r.silhouette_only.with_room();
  EXPECT_NO_THROW(carve_view_contour(r.beams, vc, CarveSettings{}, roomy));
  EXPECT_TRUE(beams_within(r.beams, roomy, r.silhouette_only));
}
TEST(Model, FlatNutHoleIsCarved) {
  const auto dir = dataset("hexnut-flat");
  const Capture c = io::read_capture(dir);
  const ModelResult r = build_model(c, {});
  const Eigen::Vector3d axis = transform_point(c.truth->world_from_object, Eigen::Vector3d::Zero());
  int hole = 0, carved = 0;
  for (double z = 0.5; z < 16; z += 0.5)
    for (double x = -10; x <= 10; x += 0.5)
      for (double y = -10; y <= 10; y += 0.5) {
        if (x * x + y * y >= 100) continue;
        ++hole;
        carved += !model_contains(r.beams, r.combined, axis + Eigen::Vector3d(x, y, z));
      }
  EXPECT_GE(double(carved) / hole, 0.8) << carved << " of " << hole << " hole samples carved";
}

TEST(Model, EmptySilhouetteNamesTheView) {
  Capture c = io::read_capture(dataset("hexnut-flat"));
  // Two bad views, segmented in parallel: the first by index is named, whichever thread failed first.
  c.views[3].image = cv::Mat(480, 640, CV_8U, cv::Scalar(8));
  c.views[6].image = cv::Mat(480, 640, CV_8U, cv::Scalar(8));
  auto names_view_3 = [](auto&& run) {
    try {
      run();
      ADD_FAILURE() << "expected a PipelineError";
    } catch (const PipelineError& e) {
      EXPECT_NE(std::string(e.what()).find("views[3]"), std::string::npos) << e.what();
    }
  };
  names_view_3([&] { build_model(c, {}); });
  names_view_3([&] { extract_silhouettes(c, {}); });  // its views on every core too
}

TEST(Silhouette, EveryViewAtOnceIsEachViewOnItsOwn) {
  // extract_silhouettes segments the views on every core: the masks are extract_silhouette's, view by view.
  const Capture c = io::read_capture(dataset("bracket-tilted"));
  const std::vector<Silhouette> all = extract_silhouettes(c, {});
  ASSERT_EQ(all.size(), c.views.size());
  for (size_t i = 0; i < c.views.size(); ++i) {
    const Silhouette one = extract_silhouette(c.views[i], i, {});
    EXPECT_EQ(cv::countNonZero(all[i].mask != one.mask), 0) << "view " << i;
    ASSERT_EQ(all[i].hole_candidates.empty(), one.hole_candidates.empty()) << "view " << i;
    if (!one.hole_candidates.empty())
      EXPECT_EQ(cv::countNonZero(all[i].hole_candidates != one.hole_candidates), 0) << "view " << i;
  }
}

TEST(Model, ModelCarvedToNothingSaysCheckTheCalibration) {
  Capture c = io::read_capture(dataset("hexnut-flat"));
  c.views[2].camera_from_world = c.views[2].camera_from_world * make_pose(
      Eigen::Matrix3d(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(200, 0, 0));
  try {
    build_model(c, {});
    FAIL() << "expected a PipelineError";
  } catch (const PipelineError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration"), std::string::npos) << e.what();
  }
}

TEST(Model, PaperAndFullModeAgreeWithoutHolesOrConcavities) {
  // A box (convex: no hole or concavity along any beam), rendered by the rig; the modes may only
  // differ where a beam grazes a silhouette's pixel staircase, which no beam-centre node sees.
  sim::SimRigSettings rig;
  rig.plan.laser_spacing = 1.0;
  const TriangleMesh box = sim::make_box(30, 20, 15);
  const sim::SimCapture cap = sim::simulate_capture(box, sim::object_pose(box, sim::PoseKind::Random, 2), rig);
  ModelSettings paper;
  paper.paper = true;
  // The same silhouettes for both (--paper also fills the paper's fatter edge region).
  Capture c = cap.capture;
  const ModelResult segmented = build_model(c, {});
  for (size_t i = 0; i < c.views.size(); ++i) c.views[i].mask = segmented.silhouettes[i].mask;
  const ModelResult a = build_model(c, {}), b = build_model(c, paper);
  const BeamModel& m = a.beams;
  int differ = 0, nodes = 0;
  for (int k = 0; k < m.nz; ++k)
    for (int j = 0; j < m.ny; ++j)
      for (int i = 0; i < m.nx; ++i) {
        const Eigen::Vector3d p(m.x_centre(i), m.y_centre(j), m.z_centre(k));
        const bool in_a = model_contains(m, a.silhouette_only, p), in_b = model_contains(m, b.silhouette_only, p);
        nodes += in_a || in_b;
        differ += in_a != in_b;
      }
  EXPECT_GT(nodes, 500);
  // Where a beam grazes a silhouette's pixel staircase, full mode keeps the gap a run of pixels
  // leaves and paper mode bridges it; with exact silhouettes a beam-centre node can sit there.
  EXPECT_LE(differ, nodes / 200) << "of " << nodes << " nodes";
}

TEST(Centering, LandsWithin2mmOfTheTrueCentreOnEveryBundledCapture) {
  for (const char* name : {"hexnut-flat", "hexnut-tilted", "bracket-flat", "bracket-tilted"}) {
    const auto dir = dataset(name);
    const Capture c = io::read_capture(dir);
    ASSERT_TRUE(c.overview);
    const auto est = find_object_centre(c.overview->image, c.camera, c.overview->camera_from_world);
    ASSERT_TRUE(est) << name;
    // The true centre: the middle of the object's footprint on the table.
    Eigen::Vector3d lo, hi;
    mesh_bounds(truth_of(dir, c), lo, hi);
    const Eigen::Vector2d truth = 0.5 * (lo + hi).head<2>();
    EXPECT_LT((est->centre.head<2>() - truth).norm(), 2.0) << name;
  }
}

TEST(Model, ReadyMadeMasksInTheCaptureAreUsed) {
  const auto dir = dataset("hexnut-flat");
  Capture c = io::read_capture(dir);
  for (size_t i = 0; i < c.views.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "truth/masks/%02zu.png", i);
    c.views[i].mask = cv::imread((dir / name).string(), cv::IMREAD_GRAYSCALE);
  }
  const ModelResult r = build_model(c, {});
  for (const auto& s : r.silhouettes) EXPECT_TRUE(s.from_capture);
  // Exact masks make a tighter hull than segmentation's (which errs a pixel or two outwards); only
  // points within half a pixel of a silhouette's rim may fall outside it (nearest-pixel rule).
  const TriangleMesh truth = truth_of(dir, c);
  const ModelAccuracy exact = evaluate_model(r.beams, r.silhouette_only, r.mesh, truth);
  const ModelResult seg = build_model(io::read_capture(dir), {});
  const ModelAccuracy segmented = evaluate_model(seg.beams, seg.silhouette_only, seg.mesh, truth);
  EXPECT_GT(exact.iou, segmented.iou);
  EXPECT_LT(exact.missed_fraction, 0.005);
}

class ModelStreamCarve : public ::testing::TestWithParam<CarveMethod> {};

TEST_P(ModelStreamCarve, AnyArrivalOrderEqualsTheBatchResult) {
  // Both carves: the contour carve's batch path prepares every view's contour up front.
  const Capture c = io::read_capture(dataset("hexnut-tilted"));
  ModelSettings settings;
  settings.carve.method = GetParam();
  const ModelResult batch = build_model(c, settings);
  ModelStream stream(c, settings);
  // Frames and views interleaved, views backwards, frames odd ones first.
  const size_t nf = c.laser->frames.size();
  for (size_t i = 1; i < nf; i += 2) stream.add_laser_frame(i, c.laser->frames[i]);
  for (size_t i = c.views.size(); i-- > 0;) stream.add_view(i, c.views[i]);
  for (size_t i = 0; i < nf; i += 2) stream.add_laser_frame(i, c.laser->frames[i]);
  const ModelResult streamed = stream.finish();
  // Slots beyond a beam's count are scratch: compare the intervals in use, bit for bit.
  auto same = [&](const BeamData& a, const BeamData& b) {
    if (a.count != b.count) return false;
    for (int beam = 0; beam < batch.beams.beam_count(); ++beam)
      if (!std::equal(a.of(beam), a.of(beam) + 2 * a.count[beam], b.of(beam))) return false;
    return true;
  };
  EXPECT_TRUE(same(streamed.silhouette_only, batch.silhouette_only));
  EXPECT_TRUE(same(streamed.combined, batch.combined));
  ASSERT_EQ(streamed.surface_points.size(), batch.surface_points.size());
  for (size_t i = 0; i < batch.surface_points.size(); ++i) ASSERT_EQ(streamed.surface_points[i], batch.surface_points[i]);
  EXPECT_EQ(streamed.mesh.triangles, batch.mesh.triangles);
  // The candidate holes saw the laser points as views and frames came, in this order too.
  int kept = 0;
  for (size_t i = 0; i < c.views.size(); ++i) {
    EXPECT_EQ(streamed.silhouettes[i].holes_kept, batch.silhouettes[i].holes_kept) << "view " << i;
    kept += batch.silhouettes[i].holes_kept;
  }
  EXPECT_GT(kept, 0) << "no hole confirmed: the test no longer covers the hole evidence";
}

INSTANTIATE_TEST_SUITE_P(Carves, ModelStreamCarve, ::testing::Values(CarveMethod::Lattice, CarveMethod::Contour),
                         [](const auto& info) { return info.param == CarveMethod::Lattice ? "lattice" : "contour"; });

TEST(ModelStream, AViewOrLaserFrameThatComesAgainGivesTheBatchResult) {
  // The laser's proofs are tested as frames come; a frame or view sent again must not leave the
  // proofs of what it replaced behind.
  const Capture c = io::read_capture(dataset("hexnut-flat"));
  const ModelResult batch = build_model(c, {});
  ModelStream stream(c, {});
  for (size_t i = 0; i < c.views.size(); ++i) stream.add_view(i, c.views[i]);
  const size_t nf = c.laser->frames.size();
  for (size_t i = 0; i < nf; ++i) stream.add_laser_frame(i, c.laser->frames[i]);
  stream.add_laser_frame(nf / 2, c.laser->frames[nf / 2]);
  stream.add_view(3, c.views[3]);
  stream.add_laser_frame(nf - 1, c.laser->frames[nf - 1]);
  const ModelResult streamed = stream.finish();
  ASSERT_EQ(streamed.combined.count, batch.combined.count);
  for (int b = 0; b < batch.beams.beam_count(); ++b)
    ASSERT_TRUE(std::equal(batch.combined.of(b), batch.combined.of(b) + 2 * batch.combined.count[b], streamed.combined.of(b)))
        << "beam " << b;
  EXPECT_EQ(streamed.mesh.triangles, batch.mesh.triangles);
}

TEST(ModelStream, AMissingViewIsNamed) {
  const Capture c = io::read_capture(dataset("hexnut-flat"));
  ModelStream stream(c, {});
  for (size_t i = 0; i + 1 < c.views.size(); ++i) stream.add_view(i, c.views[i]);
  try {
    stream.finish();
    FAIL() << "expected a PipelineError";
  } catch (const PipelineError& e) {
    EXPECT_NE(std::string(e.what()).find("views[8]"), std::string::npos) << e.what();
  }
}

TEST(ModelStream, AMissingLaserFrameIsNamed) {
  const Capture c = io::read_capture(dataset("hexnut-flat"));
  ModelStream stream(c, {});
  for (size_t i = 0; i < c.views.size(); ++i) stream.add_view(i, c.views[i]);
  for (size_t i = 0; i < c.laser->frames.size(); ++i)
    if (i != 7) stream.add_laser_frame(i, c.laser->frames[i]);
  try {
    stream.finish();
    FAIL() << "expected a PipelineError: the silhouette model alone is not what was asked for";
  } catch (const PipelineError& e) {
    EXPECT_NE(std::string(e.what()).find("laser.frames[7]"), std::string::npos) << e.what();
  }
}

TEST(Model, SurfaceSitsOnTheSilhouettesItWasCarvedFrom) {
  // The silhouette model's mesh, seen again from each view, against that view's silhouette: its
  // signed mean offset ((model area - silhouette area) / silhouette perimeter, px). The surface
  // passes through the interval ends, and where no beam runs along an edge the silhouettes place
  // its vertex: -0.61 to +0.04 px per view, -0.18 to -0.29 averaged per capture (mean |offset|
  // 0.18-0.29 against 0.39-0.55 on the interval ends only, which sat -1.47 to +0.45 px per view; a
  // surface between lattice nodes, before that, -0.42 to -3.60). The 0.5 px in every view
  // is met but for two side views of the bracket. What is left: the masks' own pixels (the model is
  // inside every view's, so each outline is the innermost of several rounded ones: -0.2 px on an
  // axis-aligned box with exact masks) and rims oblique to the grid, still bevelled.
  for (const char* name : {"hexnut-flat", "hexnut-tilted", "bracket-flat", "bracket-tilted"}) {
    const Capture c = io::read_capture(dataset(name));
    const ModelResult r = build_model(c, {});
    // The masks it was carved from: candidate holes still filled.
    const std::vector<Silhouette> carved_from = extract_silhouettes(c, {});
    const TriangleMesh mesh = extract_model_mesh(r.beams, r.silhouette_only, kernel_views(c, carved_from));
    const TriangleMesh ends_only = extract_model_mesh(r.beams, r.silhouette_only);
    double sum = 0, sum_abs = 0, sum_abs_ends_only = 0;
    for (size_t i = 0; i < c.views.size(); ++i) {
      const CameraModel& cam = c.camera_of(c.views[i]);
      const double offset = boundary_offset_px(reproject_mesh(mesh, cam, c.views[i].camera_from_world), carved_from[i].mask);
      sum += offset;
      sum_abs += std::abs(offset);
      sum_abs_ends_only += std::abs(
          boundary_offset_px(reproject_mesh(ends_only, cam, c.views[i].camera_from_world), carved_from[i].mask));
      EXPECT_LT(std::abs(offset), 0.7) << name << " view " << i;
    }
    EXPECT_LT(std::abs(sum / double(c.views.size())), 0.35) << name;
    // The silhouettes' vertices are what brings it there.
    EXPECT_LT(sum_abs, 0.8 * sum_abs_ends_only) << name;
  }
}

TEST(Model, AFeatureOneBeamWideSurvives) {
  // A wall one beam (2 mm) thick, 30 mm long and 20 mm tall, rendered: seen again from each view,
  // the model's mesh covers most of the wall's true silhouette (before, a surface between the
  // lattice nodes shaved such parts to little or nothing).
  sim::SimRigSettings rig;
  rig.render.seed = 3;
  const TriangleMesh wall = sim::make_box(2, 30, 20);
  const sim::SimCapture cap = sim::simulate_capture(wall, Pose::Identity(), rig);
  const ModelResult r = build_model(cap.capture, {});
  for (size_t i = 0; i < cap.capture.views.size(); ++i) {
    const cv::Mat seen = reproject_mesh(r.mesh, cap.capture.camera_of(cap.capture.views[i]),
                                        cap.capture.views[i].camera_from_world);
    const SilhouetteAgreement a = compare_masks(seen, cap.true_masks[i]);
    EXPECT_LT(a.missed, 0.15) << "view " << i;
  }
}

TEST(ModelMesh, AModelFillingTheWorkspaceIsItsBoxAndAnEmptyOneHasNoSurface) {
  // The field is held over the model's box only, one node beyond it: a model reaching every face
  // of the workspace takes that margin from the grid's padding. Each beam full from end to end (a
  // new BeamData): the surface spans the workspace box exactly (the ends on the faces, the top and
  // bottom midway between the last node and the padding), closed, its edges bevelled a little.
  Workspace ws;
  ws.min = Eigen::Vector3d(-10, -6, 0);
  ws.max = Eigen::Vector3d(10, 6, 8);
  const BeamModel m = make_beam_model(ws, 2.0);
  const TriangleMesh box = extract_model_mesh(m, BeamData(m));
  EXPECT_TRUE(is_closed_manifold(box));
  Eigen::Vector3d lo = box.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : box.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  EXPECT_LT((lo - ws.min).norm(), 1e-9);
  EXPECT_LT((hi - ws.max).norm(), 1e-9);
  EXPECT_GT(mesh_volume(box), 0.95 * 20.0 * 12.0 * 8.0);
  EXPECT_LE(mesh_volume(box), 20.0 * 12.0 * 8.0 + 1e-9);
  // One beam crossing of each stack left: a 2 mm cube about the node they share, in a corner.
  BeamData corner(m), empty(m);
  std::fill(corner.count.begin(), corner.count.end(), 0);
  std::fill(empty.count.begin(), empty.count.end(), 0);
  corner.count[0] = 1;                            // along x at j = 0, k = 0
  corner.of(0)[0] = m.axis_lo(0);
  corner.of(0)[1] = m.axis_lo(0) + 2.0;
  corner.count[m.nx_beams()] = 1;                 // along y at i = 0, k = 0
  corner.of(m.nx_beams())[0] = m.axis_lo(m.nx_beams());
  corner.of(m.nx_beams())[1] = m.axis_lo(m.nx_beams()) + 2.0;
  const TriangleMesh cube = extract_model_mesh(m, corner);
  EXPECT_TRUE(is_closed_manifold(cube));
  EXPECT_GT(mesh_volume(cube), 0.0);
  EXPECT_LE(mesh_volume(cube), 8.0 + 1e-9);
  EXPECT_TRUE(extract_model_mesh(m, empty).triangles.empty());
}

TEST(Model, SilhouetteVerticesAreTheMeshOfTheCombinedModelOnItsOwnSilhouettes) {
  // ModelSettings::silhouette_vertices meshes the combined model on the silhouettes it was carved
  // from (confirmed holes cleared); the default keeps the interval ends' surface.
  const Capture c = io::read_capture(dataset("bracket-tilted"));
  ModelSettings s;
  s.silhouette_vertices = true;
  const ModelResult on = build_model(c, s);
  const TriangleMesh again = extract_model_mesh(on.beams, on.combined, kernel_views(c, on.silhouettes));
  ASSERT_EQ(on.mesh.vertices.size(), again.vertices.size());
  for (size_t v = 0; v < again.vertices.size(); ++v) ASSERT_EQ(on.mesh.vertices[v], again.vertices[v]) << v;
  const ModelResult off = build_model(c, {});
  const TriangleMesh ends_only = extract_model_mesh(off.beams, off.combined);
  ASSERT_EQ(off.mesh.vertices.size(), ends_only.vertices.size());
  for (size_t v = 0; v < ends_only.vertices.size(); ++v) ASSERT_EQ(off.mesh.vertices[v], ends_only.vertices[v]) << v;
  EXPECT_NE(on.mesh.triangles.size(), off.mesh.triangles.size());
  // The twelve-tetrahedra cubes cut their faces as their neighbours do: still closed.
  EXPECT_TRUE(is_closed_manifold(on.mesh));
  EXPECT_TRUE(is_closed_manifold(off.mesh));
}
