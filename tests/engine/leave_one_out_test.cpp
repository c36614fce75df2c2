// Leave-one-out's pictures (eval/leave_one_out.hpp): with keep_masks each view left out keeps the
// others' model reprojected into it and its silhouette, and agreement_picture paints exactly the
// pixels compare_masks counts: red the silhouette missed, blue the model outside it. And the rim
// tolerance (ModelSettings::rim_tolerance_px) against the voxel peer on views that disagree.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "eval/leave_one_out.hpp"
#include "io/capture_io.hpp"
#include "robot/sim/capture_renderer.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/object_set.hpp"

using namespace beamgrasp;
namespace fs = std::filesystem;

TEST(LeaveOneOut, ThePictureShowsThePixelsTheAgreementCounts) {
  const Capture c = io::read_capture(fs::path(BEAMGRASP_SOURCE_DIR) / "datasets" / "bracket-tilted");
  const LeaveOneOut loo = leave_one_out(c, {}, size_t(4), false, true);
  ASSERT_EQ(loo.views.size(), 1u);
  const LeaveOneOutView& v = loo.views.front();
  ASSERT_EQ(v.model_mask.size(), c.views[4].image.size());
  ASSERT_EQ(v.silhouette.size(), c.views[4].image.size());
  const cv::Mat pic = agreement_picture(c.views[4].image, v.model_mask, v.silhouette);
  ASSERT_EQ(pic.type(), CV_8UC3);
  long red = 0, blue = 0, grey = 0;
  for (int y = 0; y < pic.rows; ++y)
    for (int x = 0; x < pic.cols; ++x) {
      const cv::Vec3b p = pic.at<cv::Vec3b>(y, x);
      red += p == cv::Vec3b(0, 0, 255);
      blue += p == cv::Vec3b(255, 64, 0);
      grey += p == cv::Vec3b(160, 160, 160);
    }
  const SilhouetteAgreement& a = v.agreement;
  EXPECT_EQ(red, std::lround(a.missed * double(a.silhouette_px)));
  EXPECT_EQ(blue, std::lround(a.extra * double(a.silhouette_px)));
  EXPECT_EQ(grey + red, a.silhouette_px);
  EXPECT_GT(grey, 0.8 * double(a.silhouette_px)) << "the others' model covers most of the view";
  // Without keep_masks nothing is kept.
  EXPECT_TRUE(leave_one_out(c, {}, size_t(4)).views.front().model_mask.empty());
}

namespace {

// Over every view left out: the share of the silhouettes' pixels the others' model missed (the
// beam model's and the voxel peer's), and the median IoU of each.
struct Missed {
  double ours = 0, peer = 0, ours_iou = 0, peer_iou = 0;
};
Missed missed_over_views(const Capture& c, const ModelSettings& s) {
  const LeaveOneOut loo = leave_one_out(c, s, {}, true);
  double sil = 0, ours = 0, peer = 0;
  for (const LeaveOneOutView& v : loo.views) {
    sil += double(v.agreement.silhouette_px);
    ours += v.agreement.missed * double(v.agreement.silhouette_px);
    peer += v.peer->missed * double(v.peer->silhouette_px);
  }
  return {ours / sil, peer / sil, loo.median_iou, *loo.peer_median_iou};
}

// The scissors lying flat on the rig, rendered without noise and without the laser frames: a set
// of photographs, its exact masks in true_masks.
sim::SimCapture scissors_photographed() {
  const sim::SimObject scissors = sim::sim_object("scissors");
  sim::SimRigSettings rig;
  rig.render.noise_sigma = 0;
  rig.robot_from_world = sim::default_robot_from_world();
  sim::SimCapture sim = sim::simulate_capture(scissors.mesh, sim::object_pose(scissors.mesh, sim::PoseKind::Flat, 3), rig);
  sim.capture.laser.reset();
  return sim;
}

}  // namespace

TEST(RimTolerance, ThinBladesSeenByEveryViewSurviveAsTheVoxelPeerKeepsThem) {
  // Exact masks from exact poses still disagree by up to half a pixel (each is rounded to its own
  // pixel grid), and the hull, the intersection of the views' cones, loses to each view the rims
  // the others cut: on the scissors' 5 mm blades, twice the share of the held-out view that a plain
  // voxel-centre carve misses. The default tolerance without laser frames (a pixel; half a pixel
  // did it too) brings it to no more than the peer's, at a far better IoU.
  sim::SimCapture sim = scissors_photographed();
  Capture& c = sim.capture;
  for (size_t i = 0; i < c.views.size(); ++i) c.views[i].mask = sim.true_masks[i];
  ModelSettings tight;
  tight.rim_tolerance_px_without_laser = 0;
  const Missed before = missed_over_views(c, tight), after = missed_over_views(c, {});
  EXPECT_GT(before.ours, 1.5 * before.peer) << "without the tolerance the hull misses more than the peer";
  EXPECT_LE(after.ours, after.peer);
  EXPECT_LT(after.ours, 0.6 * before.ours);
  EXPECT_GT(after.ours_iou, after.peer_iou + 0.05);
}

TEST(RimTolerance, ViewsOffByAPixelAndAHalfAreCoveredByTwoPixelsAndTheSurfaceFollows) {
  // Masks each moved 1.5 px a different way (a set whose calibration is off by that much): a pixel
  // of tolerance leaves the held-out views missing rims, two cover them. Beyond half a pixel the
  // carve grows the masks, and the mesh's silhouette vertices must stand on the grown masks too,
  // or the surface would stay inside where the carve stopped and miss the rims all the same.
  sim::SimCapture sim = scissors_photographed();
  Capture& c = sim.capture;
  for (size_t i = 0; i < c.views.size(); ++i) {
    const double a = 2.399963 * double(i);  // the golden angle: every view its own direction
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 1.5 * std::cos(a), 0, 1, 1.5 * std::sin(a));
    cv::warpAffine(sim.true_masks[i], c.views[i].mask, shift, sim.true_masks[i].size(), cv::INTER_NEAREST);
  }
  ModelSettings one, two;
  one.rim_tolerance_px_without_laser = 1;
  two.rim_tolerance_px_without_laser = 2;
  const Missed a = missed_over_views(c, one), b = missed_over_views(c, two);
  std::printf("missed: 1 px %.4f, 2 px %.4f, peer %.4f; median IoU 1 px %.3f, 2 px %.3f, peer %.3f\n", a.ours, b.ours,
              b.peer, a.ours_iou, b.ours_iou, b.peer_iou);
  // Measured: 1 px 0.021, 2 px 0.0053, the peer 0.019. With the vertices left on the masks as they
  // are (half a pixel out at most), 2 px missed 0.015.
  EXPECT_LT(b.ours, 0.4 * a.ours);
  EXPECT_LE(b.ours, 0.5 * b.peer);
  EXPECT_GT(b.ours_iou, b.peer_iou);
}
