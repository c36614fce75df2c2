// Leave-one-out's pictures (eval/leave_one_out.hpp): with keep_masks each view left out keeps the
// others' model reprojected into it and its silhouette, and agreement_picture paints exactly the
// pixels compare_masks counts: red the silhouette missed, blue the model outside it.
#include <gtest/gtest.h>

#include <filesystem>

#include "eval/leave_one_out.hpp"
#include "io/capture_io.hpp"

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
