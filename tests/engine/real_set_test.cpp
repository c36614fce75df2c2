// Real photographs: the Middlebury dino (../shared/data), imported and carved in default mode at
// 2 mm. Leave-one-out silhouette agreement over the 15 good views, its shadows never carved (no
// laser confirms them), and the hull holds the authors' tight box.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "eval/leave_one_out.hpp"
#include "engine/model/model_pipeline.hpp"
#include "io/capture_io.hpp"
#include "engine/core/camera.hpp"
#include "io/multiview_import.hpp"

using namespace beamgrasp;
namespace fs = std::filesystem;

namespace {

fs::path dino_folder() { return fs::path(BEAMGRASP_SOURCE_DIR) / ".." / "shared" / "data" / "middlebury-dinoSparseRing"; }

// The dino capture (the 15 good views), imported once per test binary.
const Capture* dino() {
  static const Capture* c = [] {
    const fs::path out = fs::temp_directory_path() / ("beamgrasp_dino_" + std::to_string(::getpid()));
    io::ImportSettings s;
    s.scale = 1000.0;
    s.only = io::middlebury_good_views(dino_folder());
    io::import_multiview(io::read_middlebury(dino_folder()), s, out);
    auto* capture = new Capture(io::read_capture(out));
    fs::remove_all(out);
    return capture;
  }();
  return c;
}

}  // namespace

TEST(RealSet, DinoLeaveOneOutAgreesAndShadowsAreNotCarved) {
  if (!fs::exists(dino_folder())) GTEST_SKIP() << "no ../shared/data/middlebury-dinoSparseRing: the real set is not here";
  const Capture& c = *dino();
  ASSERT_EQ(c.views.size(), 15u);
  const LeaveOneOut loo = leave_one_out(c, {});
  for (const auto& v : loo.views)
    std::printf("view %zu: IoU %.3f missed %.3f extra %.3f\n", v.index, v.agreement.iou, v.agreement.missed, v.agreement.extra);
  std::printf("median %.3f lowest %.3f\n", loo.median_iou, loo.min_iou);
  EXPECT_GE(loo.median_iou, 0.92);
  // The lowest is dinoSR0014: no other view bounds the hull along its lines of sight, so the rest
  // leave it 0.17 extra (model --debug on an import with --leave-out dinoSR0014 shows it).
  EXPECT_GE(loo.min_iou, 0.80);
  // The strips of dark cloth that the pad views take in are cleared (clear_dark_excess): without
  // it the view left out "missed" 0.0135 of its silhouette at the median, with it 0.0051; with the
  // mesh's vertices on the masks the carve grew by the rim tolerance, 0.0039 (the voxel peer's
  // 0.0038).
  EXPECT_LT(loo.median_missed, 0.0045);
  // Its dark shadows are candidates at most: nothing confirms them, so nothing is carved by them.
  const ModelResult r = build_model(c, {});
  int candidates = 0;
  for (const Silhouette& s : r.silhouettes) {
    EXPECT_EQ(s.holes_kept, 0);
    candidates += s.hole_candidate_count;
  }
  std::printf("%d candidate holes over the views, none carved\n", candidates);
  // The hull must contain the object: the authors' tight box (mm), to a beam and a half (the mesh
  // lies between lattice nodes, inside the carved intervals, and thin tips lose up to a beam:
  // the carving issue's unbiased surface is what closes this).
  Eigen::Vector3d lo = r.mesh.vertices.front(), hi = lo;
  for (const auto& v : r.mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d tight_lo(-61.897, -18.874, -57.845), tight_hi(10.897, 68.227, 15.495);
  EXPECT_TRUE((lo.array() <= tight_lo.array() + 3.0).all() && (hi.array() >= tight_hi.array() - 3.0).all())
      << "model box " << lo.transpose() << " .. " << hi.transpose();
}

TEST(RealSet, DinoPaperModeLeaveOneOut) {
  if (!fs::exists(dino_folder())) GTEST_SKIP() << "no ../shared/data/middlebury-dinoSparseRing: the real set is not here";
  ModelSettings paper;
  paper.paper = true;
  const LeaveOneOut loo = leave_one_out(*dino(), paper);
  std::printf("paper: median %.3f lowest %.3f\n", loo.median_iou, loo.min_iou);
  EXPECT_GE(loo.median_iou, 0.90);
}

// What bounds the lowest leave-one-out view: the other views, not the segmentation. The same
// comparison with the authors' own silhouette recipe (threshold at 0.19, dilate 10 px, erode 7 px)
// as every view's ready-made mask gives the same low view, and under 0.85 too: the hull of the
// other views is that much larger than this view's silhouette whichever way the silhouettes are
// made. Ours stays within 0.03 of theirs.
TEST(RealSet, DinoLowestLeaveOneOutViewIsBoundByTheOtherViews) {
  if (!fs::exists(dino_folder())) GTEST_SKIP() << "no ../shared/data/middlebury-dinoSparseRing: the real set is not here";
  const LeaveOneOut ours = leave_one_out(*dino(), {});
  size_t lowest = 0;
  for (const auto& v : ours.views)
    if (v.agreement.iou < ours.views[lowest].agreement.iou) lowest = v.index;
  Capture recipe = *dino();
  for (View& v : recipe.views) {
    cv::Mat grey;
    cv::cvtColor(v.image, grey, cv::COLOR_BGR2GRAY);
    cv::Mat mask = grey > 0.19 * 255;
    cv::dilate(mask, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(21, 21)));
    cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(15, 15)));
    v.mask = mask;
  }
  const LeaveOneOut theirs = leave_one_out(recipe, {});
  size_t their_lowest = 0;
  for (const auto& v : theirs.views)
    if (v.agreement.iou < theirs.views[their_lowest].agreement.iou) their_lowest = v.index;
  std::printf("lowest view: ours %zu IoU %.3f (extra %.3f); with the authors' recipe %zu IoU %.3f (extra %.3f), "
              "median %.3f\n",
              lowest, ours.views[lowest].agreement.iou, ours.views[lowest].agreement.extra, their_lowest,
              theirs.views[their_lowest].agreement.iou, theirs.views[their_lowest].agreement.extra, theirs.median_iou);
  // Measured: ours 0.821 (extra 0.188), theirs 0.846 (extra 0.178).
  EXPECT_EQ(their_lowest, lowest);
  EXPECT_GE(ours.views[lowest].agreement.iou, theirs.views[lowest].agreement.iou - 0.03);
}

// Registering the views (engine/model/view_registration.hpp) on a gantry's calibration, which needs none:
// the views' shifts are either refused (their incoherence does not fall) or small, and leave-one-out
// agreement does not suffer either way.
TEST(RealSet, DinoViewsOnAGantryNeedNoRegistration) {
  if (!fs::exists(dino_folder())) GTEST_SKIP() << "no ../shared/data/middlebury-dinoSparseRing: the real set is not here";
  Capture registered = *dino();
  ModelSettings s;
  s.registration.enabled = true;
  const std::optional<ViewRegistration> r = register_capture(registered, s);
  ASSERT_TRUE(r);
  double largest = 0;
  for (const Eigen::Vector2d& v : r->view_mm) largest = std::max(largest, (r->common_mm + v).norm());
  std::printf("registration %s: incoherence %.2f -> %.2f px, volume %.0f -> %.0f mm^3, common (%.2f, %.2f) mm, "
              "largest view shift %.2f mm, %.0f ms\n",
              r->accepted ? "kept" : "refused", r->incoherence_before_px, r->incoherence_after_px, r->volume_before_mm3,
              r->volume_after_mm3, r->common_mm.x(), r->common_mm.y(), largest, r->ms);
  EXPECT_LT(largest, 1.0);
  if (!r->accepted) {  // refused: the capture is as it was (measured: refused, 3.27 -> 3.34 px)
    for (size_t i = 0; i < registered.views.size(); ++i)
      EXPECT_TRUE((registered.views[i].camera_from_world - dino()->views[i].camera_from_world).isZero(0));
    return;
  }
  const LeaveOneOut plain = leave_one_out(*dino(), {}), after = leave_one_out(registered, {});
  std::printf("leave-one-out median %.3f -> %.3f, lowest %.3f -> %.3f\n", plain.median_iou, after.median_iou,
              plain.min_iou, after.min_iou);
  EXPECT_GE(after.median_iou, plain.median_iou - 0.005);
  EXPECT_GE(after.min_iou, plain.min_iou - 0.01);
}

// The Oxford dinosaur (../shared/data/oxford-dino): 36 turntable photographs on a blue cloth and a
// grey wall, with a mirrored, skewed projective calibration and no unit. Imported with no option
// but the format, as `beamgrasp import pmatrix` does, and modelled with the project's own
// segmentation (the colour way: its border is not dark).
namespace {

fs::path oxford_folder() { return fs::path(BEAMGRASP_SOURCE_DIR) / ".." / "shared" / "data" / "oxford-dino"; }

struct OxfordImport {
  Capture capture;
  io::ImportReport report;
};

const OxfordImport* oxford() {
  static const OxfordImport* c = [] {
    const fs::path out = fs::temp_directory_path() / ("beamgrasp_oxford_" + std::to_string(::getpid()));
    io::ImportSettings s;
    s.auto_scale = true;  // a projective P has no unit
    auto* o = new OxfordImport;
    o->report = io::import_multiview(io::read_projection_matrices(oxford_folder() / "dino_P.txt"), s, out);
    o->capture = io::read_capture(out);
    fs::remove_all(out);
    return o;
  }();
  return c;
}

}  // namespace

TEST(RealSet, OxfordDinosaurImportsWithNoOptionAndFindsItsWorkspace) {
  if (!fs::exists(oxford_folder())) GTEST_SKIP() << "no ../shared/data/oxford-dino: the real set is not here";
  const OxfordImport& o = *oxford();
  EXPECT_EQ(o.report.views, 36);
  EXPECT_TRUE(o.report.mirrored);
  EXPECT_EQ(o.report.deskewed, 36);  // its P decompose with a skew of 78 px: resampled away
  EXPECT_NE(o.report.workspace_from.find("silhouettes"), std::string::npos) << o.report.workspace_from;
  // The object's box, not the views' common field: tall and narrow (measured 56 x 72 x 120 mm), and
  // every view's silhouette inside the box's projection.
  const Eigen::Vector3d size = o.capture.workspace.max - o.capture.workspace.min;
  EXPECT_NEAR(size.maxCoeff(), 120.0, 1e-6);
  EXPECT_GT(size.minCoeff(), 40.0) << size.transpose();
  for (const View& v : o.capture.views) {
    const CameraModel& cam = o.capture.camera_of(v);
    for (double x : {o.capture.workspace.min.x(), o.capture.workspace.max.x()})
      for (double y : {o.capture.workspace.min.y(), o.capture.workspace.max.y()})
        for (double z : {o.capture.workspace.min.z(), o.capture.workspace.max.z()})
          EXPECT_TRUE(project(cam, v.camera_from_world, Eigen::Vector3d(x, y, z)).has_value());
  }
}

TEST(RealSet, OxfordDinosaurLeaveOneOutBeatsTheVoxelPeer) {
  if (!fs::exists(oxford_folder())) GTEST_SKIP() << "no ../shared/data/oxford-dino: the real set is not here";
  const Capture& c = oxford()->capture;
  for (const Silhouette& s : extract_silhouettes(c, {})) EXPECT_TRUE(s.by_colour);
  // Four views a quarter turn apart (the whole set takes four minutes: `beamgrasp loo` on the
  // import gives median 0.970, lowest 0.953, against the voxel-centre peer's 0.879 and 0.856;
  // these four measured 0.960-0.975).
  std::vector<double> ious;
  double missed = 0, peer_missed = 0;
  for (size_t view : {0, 9, 18, 27}) {
    const LeaveOneOut loo = leave_one_out(c, {}, view, true);
    const LeaveOneOutView& v = loo.views.front();
    missed += v.agreement.missed;
    peer_missed += v.peer->missed;
    std::printf("view %zu: IoU %.3f missed %.3f extra %.3f; peer IoU %.3f missed %.3f\n", view, v.agreement.iou,
                v.agreement.missed, v.agreement.extra, v.peer->iou, v.peer->missed);
    EXPECT_GE(v.agreement.iou, 0.93) << "view " << view;
    EXPECT_GE(v.agreement.iou, v.peer->iou) << "view " << view;
    ious.push_back(v.agreement.iou);
  }
  std::sort(ious.begin(), ious.end());
  EXPECT_GE(0.5 * (ious[1] + ious[2]), 0.95);
  // What the held-out views lose at their rims: with half a pixel of rim tolerance these four
  // missed 0.050 of their silhouettes together against the peer's 0.104; with none, 0.094, where
  // the views' half-pixel disagreements cut each other's rims. The default is now a pixel.
  EXPECT_LE(missed, 0.7 * peer_missed);
}
