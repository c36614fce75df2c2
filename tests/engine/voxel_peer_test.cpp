// The crude peer of leave-one-out (eval/voxel_peer.hpp): on a bundled rendered capture a
// voxel-centre carve of every view is a hull (it misses almost none of any view's silhouette), and
// on the Middlebury dino (real photographs, ../shared/data) `leave_one_out(..., peer)` reports it
// beside every view, behind the beam model's median.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "eval/leave_one_out.hpp"
#include "eval/voxel_peer.hpp"
#include "engine/model/model_pipeline.hpp"
#include "io/capture_io.hpp"
#include "io/multiview_import.hpp"

using namespace beamgrasp;
namespace fs = std::filesystem;

TEST(VoxelPeer, AVoxelCentreCarveOfEveryViewIsAHull) {
  const Capture c = io::read_capture(fs::path(BEAMGRASP_SOURCE_DIR) / "datasets" / "hexnut-flat");
  const ModelResult m = build_model(c, {});
  std::vector<cv::Mat> masks;
  std::vector<size_t> all;
  for (size_t i = 0; i < c.views.size(); ++i) {
    masks.push_back(m.silhouettes[i].mask);
    all.push_back(i);
  }
  const VoxelCarve voxels = voxel_centre_carve(c, masks, all, 2.0);
  ASSERT_GT(voxels.kept.size(), 100u);
  for (size_t i = 0; i < c.views.size(); ++i) {
    const SilhouetteAgreement a =
        compare_masks(reproject_voxels(voxels, c.camera_of(c.views[i]), c.views[i].camera_from_world), masks[i]);
    // Cubes 2 mm a side over a silhouette it was carved by: a hull, a little fat at the rims.
    EXPECT_LT(a.missed, 0.02) << "view " << i;
    EXPECT_GT(a.iou, 0.8) << "view " << i;
  }
  // Fewer views keep more voxels.
  const VoxelCarve fewer = voxel_centre_carve(c, masks, {0, 1, 2}, 2.0);
  EXPECT_GT(fewer.kept.size(), voxels.kept.size());
}

TEST(VoxelPeer, TheDinosLeaveOneOutReportsThePeerBesideEveryView) {
  const fs::path dino = fs::path(BEAMGRASP_SOURCE_DIR) / ".." / "shared" / "data" / "middlebury-dinoSparseRing";
  if (!fs::exists(dino)) GTEST_SKIP() << "no ../shared/data/middlebury-dinoSparseRing: the real set is not here";
  const fs::path out = fs::temp_directory_path() / ("beamgrasp_peer_dino_" + std::to_string(::getpid()));
  io::ImportSettings s;
  s.scale = 1000.0;
  s.only = io::middlebury_good_views(dino);
  io::import_multiview(io::read_middlebury(dino), s, out);
  const Capture c = io::read_capture(out);
  fs::remove_all(out);
  const LeaveOneOut loo = leave_one_out(c, {}, std::nullopt, true);
  ASSERT_EQ(loo.views.size(), 15u);
  for (const auto& v : loo.views) {
    ASSERT_TRUE(v.peer.has_value());
    std::printf("view %zu: ours IoU %.3f missed %.3f, peer IoU %.3f missed %.3f\n", v.index, v.agreement.iou,
                v.agreement.missed, v.peer->iou, v.peer->missed);
  }
  ASSERT_TRUE(loo.peer_median_iou.has_value());
  std::printf("median: ours %.3f, peer %.3f\n", loo.median_iou, *loo.peer_median_iou);
  // Measured: ours 0.949, the peer 0.933; lowest 0.822 against 0.771.
  EXPECT_GT(loo.median_iou, *loo.peer_median_iou);
  EXPECT_GT(loo.min_iou, *loo.peer_min_iou);
  EXPECT_GT(*loo.peer_median_iou, 0.85);  // the peer is a real carve, not an empty mask
}
