// Undistortion inverts the lens model to rounding: undistorted pixels project back onto themselves,
// and agree with OpenCV's iterative undistortPoints, over the whole image and for strong lenses.
#include <gtest/gtest.h>

#include <random>

#include <opencv2/calib3d.hpp>

#include "engine/core/camera.hpp"

using namespace beamgrasp;

TEST(Camera, UndistortionInvertsTheLensModelOverTheWholeImage) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 639.5), v(-0.5, 479.5), k(-1, 1);
  for (int lens = 0; lens < 6; ++lens) {
    CameraModel cam = default_camera(true);
    if (lens > 0) cam.dist = {0.3 * k(rng), 0.2 * k(rng), 0.003 * k(rng), 0.003 * k(rng), 0.05 * k(rng)};
    std::vector<Eigen::Vector2d> px;
    for (int i = 0; i < 500; ++i) px.emplace_back(u(rng), v(rng));
    px.emplace_back(-0.5, -0.5);  // the corners: the largest radius
    px.emplace_back(639.5, 479.5);
    const std::vector<Eigen::Vector2d> norm = undistort_pixels(cam, px);
    const kernels::ProjectionCamera pc = projection_camera(cam, Pose::Identity());
    std::vector<cv::Point2d> in, cvn;
    for (const auto& p : px) in.emplace_back(p.x(), p.y());
    cv::Mat kk(3, 3, CV_64F), d(1, 5, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) kk.at<double>(r, c) = cam.K(r, c);
    for (int i = 0; i < 5; ++i) d.at<double>(0, i) = cam.dist[i];
    cv::undistortPoints(in, cvn, kk, d, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-14));
    for (size_t i = 0; i < px.size(); ++i) {
      const double c[3] = {norm[i].x(), norm[i].y(), 1.0};
      double pu, pv;
      kernels::camera_to_pixel(pc, c, pu, pv);
      ASSERT_NEAR(pu, px[i].x(), 1e-9) << "lens " << lens << " pixel " << i;
      ASSERT_NEAR(pv, px[i].y(), 1e-9) << "lens " << lens << " pixel " << i;
      EXPECT_NEAR(norm[i].x(), cvn[i].x, 1e-9) << "lens " << lens << " pixel " << i;
      EXPECT_NEAR(norm[i].y(), cvn[i].y, 1e-9) << "lens " << lens << " pixel " << i;
    }
  }
}
