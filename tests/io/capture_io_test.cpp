// Capture folders: write-then-read round trip, and every class of bad input the spec lists.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "io/capture_io.hpp"

using namespace beamgrasp;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

Capture small_capture() {
  Capture c;
  c.camera.width = 64;
  c.camera.height = 48;
  c.camera.K << 100, 0, 31.5, 0, 100, 23.5, 0, 0, 1;
  c.camera.dist = {-0.1, 0.01, 0.001, -0.002, 0.0};
  c.outside_image = OutsideImage::Keep;
  c.robot_from_world = make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(400, 0, 0));
  for (int i = 0; i < 2; ++i) {
    View v;
    v.camera_from_world = look_at(Eigen::Vector3d(10.0 * i, 5, 300), Eigen::Vector3d::Zero());
    v.image = cv::Mat(48, 64, CV_8U, cv::Scalar(10 + i));
    cv::circle(v.image, {32, 24}, 10, cv::Scalar(200), -1);
    if (i == 1) {
      v.mask = cv::Mat(48, 64, CV_8U, cv::Scalar(0));
      cv::circle(v.mask, {32, 24}, 10, cv::Scalar(255), -1);
    }
    c.views.push_back(v);
  }
  Laser l;
  l.plane_in_camera = Eigen::Vector4d(0, -0.6, 0.8, -100);
  l.origin_in_camera = Eigen::Vector3d(0, -80, 20);
  View f;
  f.camera_from_world = look_at(Eigen::Vector3d(-100, 0, 250), Eigen::Vector3d(0, 0, 0));
  f.image = cv::Mat(48, 64, CV_8UC3, cv::Scalar(5, 5, 5));
  cv::line(f.image, {0, 20}, {63, 22}, cv::Scalar(0, 0, 250));
  l.frames.push_back(f);
  c.laser = l;
  return c;
}

class CaptureIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("beamgrasp-capture-io-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    io::write_capture(small_capture(), dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The capture.json as written, before any test edits it.
  json load() {
    if (original_.is_null()) {
      std::ifstream in(dir_ / "capture.json");
      original_ = json::parse(in);
    }
    return original_;
  }
  void save(const json& j) {
    std::ofstream out(dir_ / "capture.json");
    out << j.dump(1);
  }
  // Expects read_capture to fail with a message that contains `needle`.
  void expect_error(const std::string& needle) {
    try {
      io::read_capture(dir_);
      FAIL() << "expected an InputError mentioning " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  fs::path dir_;
  json original_;
};

}  // namespace

TEST_F(CaptureIo, WriteThenReadReturnsEqualData) {
  const Capture a = small_capture();
  const Capture b = io::read_capture(dir_);
  EXPECT_EQ(b.camera.width, 64);
  EXPECT_EQ(b.camera.K, a.camera.K);
  EXPECT_EQ(b.camera.dist, a.camera.dist);
  EXPECT_EQ(b.outside_image, OutsideImage::Keep);
  ASSERT_TRUE(b.robot_from_world);
  EXPECT_EQ(*b.robot_from_world, *a.robot_from_world);
  ASSERT_EQ(b.views.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(b.views[i].camera_from_world.isApprox(a.views[i].camera_from_world, 1e-15));
    EXPECT_EQ(cv::norm(b.views[i].image, a.views[i].image, cv::NORM_INF), 0.0);
  }
  EXPECT_TRUE(b.views[0].mask.empty());
  ASSERT_FALSE(b.views[1].mask.empty());
  EXPECT_EQ(cv::norm(b.views[1].mask, a.views[1].mask, cv::NORM_INF), 0.0);
  ASSERT_TRUE(b.laser);
  EXPECT_EQ(b.laser->plane_in_camera, a.laser->plane_in_camera);
  EXPECT_EQ(*b.laser->origin_in_camera, *a.laser->origin_in_camera);
  ASSERT_EQ(b.laser->frames.size(), 1u);
  EXPECT_EQ(cv::norm(b.laser->frames[0].image, a.laser->frames[0].image, cv::NORM_INF), 0.0);
}

TEST_F(CaptureIo, RewriteReplacesAtomicallyAndLeavesNoTemporaries) {
  io::write_capture(small_capture(), dir_);
  for (const auto& e : fs::directory_iterator(dir_.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(dir_.filename().string() + ".tmp-"), std::string::npos);
  EXPECT_NO_THROW(io::read_capture(dir_));
}

TEST_F(CaptureIo, MissingKey) {
  json j = load();
  j["camera"].erase("K");
  save(j);
  expect_error("camera.K");
  j = load();
  j.erase("workspace");
  save(j);
  expect_error("workspace");
  j = load();
  j["views"][1].erase("camera_from_world");
  save(j);
  expect_error("views[1].camera_from_world");
}

TEST_F(CaptureIo, WrongMatrixLength) {
  json j = load();
  j["views"][0]["camera_from_world"].erase(15);
  save(j);
  expect_error("views[0].camera_from_world");
  j = load();
  j["camera"]["dist"] = {0.1, 0.2};
  save(j);
  expect_error("camera.dist");
}

TEST_F(CaptureIo, NonFiniteNumber) {
  // JSON has no NaN: an overflowing literal is the way a non-finite number reaches a file.
  std::string text;
  {
    std::ifstream in(dir_ / "capture.json");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  json j = load();
  j["laser"]["plane_in_camera"][3] = 123456.0;
  save(j);
  {
    std::ifstream in(dir_ / "capture.json");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto at = text.find("123456.0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 8, "1e999");
  {
    std::ofstream out(dir_ / "capture.json");
    out << text;
  }
  // The parser refuses the overflow; the error names the file and the literal.
  expect_error("capture.json");
  expect_error("1e999");
}

TEST_F(CaptureIo, NonRigidPose) {
  json j = load();
  j["views"][0]["camera_from_world"][0] = j["views"][0]["camera_from_world"][0].get<double>() + 0.05;
  save(j);
  expect_error("views[0].camera_from_world");
  j = load();
  // A reflection: orthonormal but determinant -1.
  j["robot_from_world"] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  save(j);
  expect_error("robot_from_world");
}

TEST_F(CaptureIo, MissingImage) {
  fs::remove(dir_ / "views" / "01.png");
  expect_error("views/01.png");
}

TEST_F(CaptureIo, UndecodableImage) {
  {
    std::ofstream out(dir_ / "laser" / "000.png", std::ios::trunc);
    out << "not a png";
  }
  expect_error("laser/000.png");
}

TEST_F(CaptureIo, ImageSizeDisagreesWithCamera) {
  cv::imwrite((dir_ / "masks" / "01.png").string(), cv::Mat(40, 64, CV_8U, cv::Scalar(0)));
  expect_error("masks/01.png");
}

TEST_F(CaptureIo, PathLeavingTheFolder) {
  json j = load();
  j["views"][0]["image"] = "../elsewhere.png";
  save(j);
  expect_error("views[0].image");
  j["views"][0]["image"] = "/etc/passwd";
  save(j);
  expect_error("views[0].image");
  j["views"][0]["image"] = "views/../../x.png";
  save(j);
  expect_error("leaves the capture folder");
}

TEST_F(CaptureIo, UnknownKeysAreIgnoredAndBadEnumsNamed) {
  json j = load();
  j["something_new"] = {1, 2, 3};
  save(j);
  EXPECT_NO_THROW(io::read_capture(dir_));
  j["outside_image"] = "maybe";
  save(j);
  expect_error("outside_image");
}

TEST_F(CaptureIo, ErrorsNameTheCaptureFile) {
  json j = load();
  j.erase("format");
  save(j);
  expect_error((dir_ / "capture.json").string());
}
