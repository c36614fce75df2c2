// Public multi-view sets in: the Middlebury dino (real photographs, ../shared/data) imported both
// from its K, R, t file and from the 3x4 projection matrices those make, giving the same cameras;
// a view left out goes under truth/; bad input names the file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/camera.hpp"
#include "base/error.hpp"
#include "io/capture_io.hpp"
#include "io/multiview_import.hpp"

using namespace beamgrasp;
namespace fs = std::filesystem;

namespace {

fs::path dino_folder() { return fs::path(BEAMGRASP_SOURCE_DIR) / ".." / "shared" / "data" / "middlebury-dinoSparseRing"; }

fs::path temp(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("beamgrasp_import_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

}  // namespace

TEST(Import, MiddleburyAndProjectionMatricesGiveTheSameCameras) {
  if (!fs::exists(dino_folder())) GTEST_SKIP() << "no ../shared/data/middlebury-dinoSparseRing: the real set is not here";
  const auto views = io::read_middlebury(dino_folder());
  ASSERT_EQ(views.size(), 16u);
  const auto good = io::middlebury_good_views(dino_folder());
  ASSERT_EQ(good.size(), 15u);
  // The same views as one P = K [R | t] per line.
  const fs::path list = temp("plist.txt");
  {
    std::ofstream out(list);
    out.precision(17);
    for (const auto& v : views) {
      Eigen::Matrix<double, 3, 4> Rt;
      Rt << v.R, v.t;
      const Eigen::Matrix<double, 3, 4> P = 7.5 * v.K * Rt;  // any scale
      out << v.name;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 4; ++b) out << " " << P(a, b);
      out << "\n";
    }
  }
  const auto from_p = io::read_projection_matrices(list, dino_folder());
  ASSERT_EQ(from_p.size(), views.size());
  for (size_t i = 0; i < views.size(); ++i) {
    EXPECT_LT((from_p[i].K - views[i].K).norm(), 1e-6 * views[i].K.norm()) << i;
    EXPECT_LT((from_p[i].R - views[i].R).norm(), 1e-9) << i;
    EXPECT_LT((from_p[i].t - views[i].t).norm(), 1e-9) << i;
  }
  // Imported with one view left out: the capture reads back, with 14 views (the good ones less
  // one), the workspace holds the authors' tight box, and the view left out is under truth/.
  io::ImportSettings s;
  s.scale = 1000.0;
  s.only = good;
  s.leave_out = {"dinoSR0003"};
  const fs::path out = temp("capture");
  const io::ImportReport r = io::import_multiview(views, s, out);
  EXPECT_EQ(r.views, 14);
  EXPECT_EQ(r.held_out, 1);
  const Capture c = io::read_capture(out);
  EXPECT_EQ(c.views.size(), 14u);
  EXPECT_EQ(c.outside_image, OutsideImage::Keep);
  const Eigen::Vector3d tight_lo(-61.897, -18.874, -57.845), tight_hi(10.897, 68.227, 15.495);
  EXPECT_TRUE((c.workspace.min.array() <= tight_lo.array()).all() && (c.workspace.max.array() >= tight_hi.array()).all())
      << c.workspace.min.transpose() << " .. " << c.workspace.max.transpose();
  std::vector<std::string> names;
  const auto held = io::read_held_out_views(out, &names);
  ASSERT_EQ(held.size(), 1u);
  EXPECT_EQ(names[0], "dinoSR0003.png");
  // The held-out camera projects the tight box's centre into its image.
  const auto uv = project(*held[0].camera, held[0].camera_from_world, 0.5 * (tight_lo + tight_hi));
  ASSERT_TRUE(uv.has_value());
  EXPECT_TRUE(uv->x() > 0 && uv->x() < 640 && uv->y() > 0 && uv->y() < 480) << uv->transpose();
  fs::remove_all(out);
  fs::remove(list);
}

TEST(Import, ProjectionDecompositionRecoversAKnownCamera) {
  // A synthetic camera with skew-free K, a rotation and a translation; P scaled by -3.
  io::SourceView truth;
  truth.K << 800, 0, 320, 0, 810, 240, 0, 0, 1;
  truth.R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  truth.t = Eigen::Vector3d(10, -20, 500);
  Eigen::Matrix<double, 3, 4> Rt;
  Rt << truth.R, truth.t;
  const io::SourceView v = io::decompose_projection(-3.0 * truth.K * Rt, "test");
  EXPECT_LT((v.K - truth.K).norm(), 1e-8);
  EXPECT_LT((v.R - truth.R).norm(), 1e-10);
  EXPECT_LT((v.t - truth.t).norm(), 1e-8);
}

TEST(Import, BadInputNamesTheFileAndLine) {
  const fs::path dir = temp("bad");
  fs::create_directories(dir);
  {
    std::ofstream(dir / "x_par.txt") << "2\nimg1.png 1 0 0 0 1 0 0 0 1 1 0 0 0 1 0 0 0 1 0 0 1\nimg2.png 1 2 3\n";
  }
  try {
    io::read_middlebury(dir);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x_par.txt line 3"), std::string::npos) << e.what();
  }
  {
    std::ofstream(dir / "p.txt") << "img1.png 1 0 0 0 0 1 0 0 0 0 0 0\n";
  }
  try {
    io::read_projection_matrices(dir / "p.txt");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.txt line 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::up_rotation("w"), InputError);
  fs::remove_all(dir);
}

TEST(Import, ASkewedCameraIsResampledToOneWithoutSkew) {
  // A camera with a 40 px skew (as a decomposed projection matrix has) sees a bright dot at the
  // point X. The capture's camera has no skew, and its image shows the dot where that camera
  // projects X: the same row, the column moved by the row's shift.
  io::SourceView v;
  v.name = "skewed.png";
  v.K << 800, 40, 330, 0, 780, 250, 0, 0, 1;
  v.R = Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 0, 0)).toRotationMatrix();
  v.t = Eigen::Vector3d(5, -8, 400);
  const Eigen::Vector3d X(12, -30, 20);
  const Eigen::Vector3d x = v.K * (v.R * X + v.t);
  const double u = x.x() / x.z(), vv = x.y() / x.z();
  cv::Mat image = cv::Mat::zeros(480, 640, CV_8UC3);
  cv::circle(image, cv::Point(int(std::lround(u)), int(std::lround(vv))), 3, cv::Scalar(255, 255, 255), cv::FILLED);
  const fs::path dir = temp("skew");
  fs::create_directories(dir);
  v.image = dir / v.name;
  cv::imwrite(v.image.string(), image);
  io::ImportSettings s;
  s.box = Workspace{{-60, -60, -60}, {60, 60, 60}};
  const fs::path out = temp("skew_capture");
  const io::ImportReport r = io::import_multiview({v}, s, out);
  EXPECT_EQ(r.deskewed, 1);
  const Capture c = io::read_capture(out);
  const CameraModel& cam = c.camera_of(c.views[0]);
  EXPECT_EQ(cam.K(0, 1), 0.0);
  EXPECT_EQ(cam.K(0, 0), 800.0);
  const auto uv = project(cam, c.views[0].camera_from_world, X);
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->y(), vv, 1e-9);
  EXPECT_GT(std::abs(uv->x() - u), 1.0);  // the row moved: the case can fail
  // The dot's centroid in the resampled image.
  cv::Mat grey;
  cv::cvtColor(c.views[0].image, grey, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(grey > 128, true);
  EXPECT_NEAR(m.m10 / m.m00, std::lround(u) + (uv->x() - u), 0.6);
  EXPECT_NEAR(m.m01 / m.m00, std::lround(vv), 0.6);
  fs::remove_all(dir);
  fs::remove_all(out);
}
