// COLMAP and NeRF captures in: hand-written fixtures with a known point and the pixel it must
// project to (each format's pixel convention and camera axes), a bundled rendered capture written
// in each format and read back to the same cameras, up and scale found where the source has none,
// a leading count line in a projection list, and bad input named by file, line and field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "base/error.hpp"
#include "engine/core/camera.hpp"
#include "engine/model/model_pipeline.hpp"
#include "io/capture_io.hpp"
#include "io/colmap_import.hpp"
#include "io/multiview_import.hpp"
#include "io/nerf_import.hpp"
#include "tests/support/scratch_root.hpp"

using namespace beamgrasp;
namespace fs = std::filesystem;

namespace {

fs::path temp(const std::string& name) {
  static const test_support::ScratchRoot root("beamgrasp_colmap_nerf_");
  return root.fresh(name);
}

void blank_image(const fs::path& file, int w, int h) { cv::imwrite(file.string(), cv::Mat(h, w, CV_8UC3, cv::Scalar(0, 0, 0))); }

// Imports `views` as they are (scale 1, z up, a box) and reads the capture back.
Capture imported(const std::vector<io::SourceView>& views, const fs::path& out) {
  io::ImportSettings s;
  s.box = Workspace{{-50, -50, -50}, {50, 50, 50}};
  io::import_multiview(views, s, out);
  return io::read_capture(out);
}

Eigen::Vector2d pixel(const Capture& c, size_t view, const Eigen::Vector3d& p) {
  const auto uv = project(c.camera_of(c.views[view]), c.views[view].camera_from_world, p);
  EXPECT_TRUE(uv.has_value());
  return uv ? *uv : Eigen::Vector2d(-1, -1);
}

template <class F>
std::string input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST(ColmapImport, AKnownPointLandsOnItsPixel) {
  const fs::path dir = temp("colmap_fixture");
  blank_image(dir / "a.png", 640, 480);
  blank_image(dir / "b.png", 640, 480);
  std::ofstream(dir / "cameras.txt") << "# Camera list\n1 PINHOLE 640 480 500 520 320 240\n"
                                        "2 OPENCV 640 480 500 500 320 240 -0.1 0.01 0.001 -0.002\n";
  // a: no rotation, 100 units in front. b: turned 90 degrees about z (QW = QZ = 1/sqrt 2), camera 2.
  const double h = std::sqrt(0.5);
  std::ofstream(dir / "images.txt") << "# Image list\n1 1 0 0 0 0 0 100 1 a.png\n12.5 7.5 3\n"
                                    << "2 " << h << " 0 0 " << h << " 0 0 100 2 b.png\n\n";
  const auto views = io::read_colmap(dir);
  ASSERT_EQ(views.size(), 2u);
  const Capture c = imported(views, temp("colmap_fixture_capture"));
  // (10, 5, 0) is (10, 5, 100) in camera a: u = 500 * 0.1 + 320 in COLMAP's pixels, whose top-left
  // centre is (0.5, 0.5); the capture's is (0, 0).
  const Eigen::Vector2d a = pixel(c, 0, {10, 5, 0});
  EXPECT_NEAR(a.x(), 369.5, 1e-9);
  EXPECT_NEAR(a.y(), 240 + 520 * 0.05 - 0.5, 1e-9);
  // In b the rotation takes x to y: (10, 0, 0) is (0, 10, 100), below the centre; OPENCV's terms are
  // carried as they are.
  const CameraModel& kb = c.camera_of(c.views[1]);
  EXPECT_EQ(kb.dist, (std::array<double, 5>{-0.1, 0.01, 0.001, -0.002, 0}));
  const Eigen::Vector2d b = pixel(c, 1, {10, 0, 0});
  CameraModel undistorted = kb;
  undistorted.dist = {};
  const Eigen::Vector2d b0 = *project(undistorted, c.views[1].camera_from_world, {10, 0, 0});
  EXPECT_NEAR(b0.x(), 319.5, 1e-9);
  EXPECT_NEAR(b0.y(), 289.5, 1e-9);
  EXPECT_GT((b - b0).norm(), 0.02);  // the distortion moved it (0.036 px, r = 0.1)
}

TEST(NerfImport, AKnownPointLandsOnItsPixel) {
  const fs::path dir = temp("nerf_fixture");
  fs::create_directories(dir / "train");
  blank_image(dir / "train" / "r_0.png", 640, 480);
  // The camera at (0, 0, 100) looking down world -z (OpenGL: it looks down its own -z, y up), with
  // file_path given without its extension.
  std::ofstream(dir / "transforms.json") << R"({"fl_x": 500, "fl_y": 500, "cx": 320, "cy": 240, "w": 640, "h": 480,
    "frames": [{"file_path": "./train/r_0",
                "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,100],[0,0,0,1]]}]})";
  const auto views = io::read_nerf(dir);
  ASSERT_EQ(views.size(), 1u);
  EXPECT_EQ(views[0].name, "r_0.png");
  const Capture c = imported(views, temp("nerf_fixture_capture"));
  // World +x is image right, world +y image up (the camera's y is up): v falls.
  const Eigen::Vector2d px = pixel(c, 0, {10, 0, 0}), py = pixel(c, 0, {0, 10, 0});
  EXPECT_NEAR(px.x(), 369.5, 1e-9);
  EXPECT_NEAR(px.y(), 239.5, 1e-9);
  EXPECT_NEAR(py.x(), 319.5, 1e-9);
  EXPECT_NEAR(py.y(), 189.5, 1e-9);
  // camera_angle_x instead of fl_x, the size from the image: the same focal length.
  std::ofstream(dir / "transforms.json") << R"({"camera_angle_x": )" << std::setprecision(17) << 2 * std::atan(320.0 / 500.0) << R"(,
    "frames": [{"file_path": "train/r_0.png", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,100],[0,0,0,1]]}]})";
  EXPECT_NEAR(io::read_nerf(dir / "transforms.json")[0].K(0, 0), 500.0, 1e-9);
}

// A bundled rendered capture written in each format by an independent writer here, read back:
// every view projects the workspace's corners to the same pixels, and it models to the same volume.
TEST(ColmapNerfImport, ABundledCaptureComesBackAsItWas) {
  const fs::path src = fs::path(BEAMGRASP_SOURCE_DIR) / "datasets" / "hexnut-tilted";
  const Capture truth = io::read_capture(src);
  const fs::path dir = temp("roundtrip");
  fs::create_directories(dir / "images");
  std::ofstream cams(dir / "cameras.txt"), imgs(dir / "images.txt");
  cams.precision(17);
  imgs.precision(17);
  nlohmann::json nerf;
  nerf["frames"] = nlohmann::json::array();
  for (size_t i = 0; i < truth.views.size(); ++i) {
    const View& v = truth.views[i];
    const CameraModel& k = truth.camera_of(v);
    ASSERT_EQ(k.dist[4], 0.0) << "OPENCV has no k3";
    const std::string name = "v" + std::to_string(i) + ".png";
    fs::copy_file(src / v.image_file, dir / "images" / name);
    cams << i + 1 << " OPENCV " << k.width << " " << k.height << " " << k.fx() << " " << k.fy() << " " << k.cx() + 0.5
         << " " << k.cy() + 0.5 << " " << k.dist[0] << " " << k.dist[1] << " " << k.dist[2] << " " << k.dist[3] << "\n";
    const Eigen::Quaterniond q(Eigen::Matrix3d(v.camera_from_world.topLeftCorner<3, 3>()));
    const Eigen::Vector3d t = v.camera_from_world.topRightCorner<3, 1>();
    imgs << i + 1 << " " << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << " " << t.x() << " " << t.y() << " "
         << t.z() << " " << i + 1 << " " << name << "\n\n";
    const Pose c2w = rigid_inverse(v.camera_from_world);
    Eigen::Matrix4d gl = c2w;
    gl.col(1) *= -1;
    gl.col(2) *= -1;
    nlohmann::json tm = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) tm.push_back({gl(r, 0), gl(r, 1), gl(r, 2), gl(r, 3)});
    nerf["frames"].push_back({{"file_path", "images/v" + std::to_string(i)}, {"transform_matrix", tm},
                              {"fl_x", k.fx()}, {"fl_y", k.fy()}, {"cx", k.cx() + 0.5}, {"cy", k.cy() + 0.5},
                              {"k1", k.dist[0]}, {"k2", k.dist[1]}, {"p1", k.dist[2]}, {"p2", k.dist[3]}});
  }
  cams.close();
  imgs.close();
  std::ofstream(dir / "transforms.json") << nerf.dump(1);
  // The formats hold views only: the truth modelled without its laser frames.
  Capture views_only = truth;
  views_only.laser.reset();
  const double truth_volume = mesh_volume(build_model(views_only, {}).mesh);
  for (const char* format : {"colmap", "nerf"}) {
    const auto views = std::string(format) == "colmap" ? io::read_colmap(dir) : io::read_nerf(dir);
    ASSERT_EQ(views.size(), truth.views.size()) << format;
    io::ImportSettings s;
    s.box = truth.workspace;
    s.outside = truth.outside_image;
    const fs::path out = temp(std::string("roundtrip_") + format);
    io::import_multiview(views, s, out);
    const Capture c = io::read_capture(out);
    for (size_t i = 0; i < c.views.size(); ++i)
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d p(corner & 1 ? truth.workspace.max.x() : truth.workspace.min.x(),
                                corner & 2 ? truth.workspace.max.y() : truth.workspace.min.y(),
                                corner & 4 ? truth.workspace.max.z() : truth.workspace.min.z());
        const auto a = project(truth.camera_of(truth.views[i]), truth.views[i].camera_from_world, p);
        const auto b = project(c.camera_of(c.views[i]), c.views[i].camera_from_world, p);
        ASSERT_EQ(a.has_value(), b.has_value());
        if (a) {
          EXPECT_LT((*a - *b).norm(), 1e-6) << format << " view " << i << " corner " << corner;
        }
      }
    EXPECT_NEAR(mesh_volume(build_model(c, {}).mesh), truth_volume, 1e-3 * truth_volume) << format;
    // With no box, scale or up given: up from the cameras' ring (the rig's eight views around the
    // object stand on a circle about world z), the workspace made 120 mm on its longest side.
    io::ImportSettings found;
    found.auto_scale = true;
    found.up = "auto";
    const fs::path out2 = temp(std::string("found_") + format);
    const io::ImportReport r = io::import_multiview(views, found, out2);
    EXPECT_GT(r.up_in_source.z(), std::cos(2.0 * std::numbers::pi / 180)) << format << ": up " << r.up_in_source.transpose();
    EXPECT_NEAR((r.workspace.max - r.workspace.min).maxCoeff(), 120.0, 1e-6) << format;
    EXPECT_GT(r.scale, 0.0);
    fs::remove_all(out);
    fs::remove_all(out2);
  }
  fs::remove_all(dir);
}

TEST(ProjectionListImport, ALeadingCountLineIsTheViewCount) {
  const fs::path dir = temp("count");
  blank_image(dir / "a.png", 640, 480);
  blank_image(dir / "b.png", 640, 480);
  const std::string p = " 500 0 320 0 0 500 240 0 0 0 1 100\n";
  std::ofstream(dir / "P.txt") << "2\na.png" << p << "b.png" << p;
  EXPECT_EQ(io::read_projection_matrices(dir / "P.txt").size(), 2u);
  std::ofstream(dir / "P.txt") << "3\na.png" << p << "b.png" << p;
  EXPECT_NE(input_error([&] { io::read_projection_matrices(dir / "P.txt"); }).find("P.txt line 1: counts 3 views"),
            std::string::npos);
}

TEST(ColmapNerfImport, BadInputNamesTheFileLineAndField) {
  const fs::path dir = temp("bad");
  blank_image(dir / "a.png", 640, 480);
  std::ofstream(dir / "cameras.txt") << "1 FISHEYE 640 480 500 320 240 0.1\n";
  std::ofstream(dir / "images.txt") << "1 1 0 0 0 0 0 100 1 a.png\n";
  EXPECT_NE(input_error([&] { io::read_colmap(dir); }).find("cameras.txt line 1: camera model FISHEYE"), std::string::npos);
  std::ofstream(dir / "cameras.txt") << "1 PINHOLE 640 480 500 500 320\n";
  EXPECT_NE(input_error([&] { io::read_colmap(dir); }).find("PINHOLE takes 4 parameters"), std::string::npos);
  std::ofstream(dir / "cameras.txt") << "1 PINHOLE 640 480 500 500 320 240\n";
  std::ofstream(dir / "images.txt") << "# two comment lines\n#\n1 1 0 0 0 0 0 100 7 a.png\n";
  EXPECT_NE(input_error([&] { io::read_colmap(dir); }).find("images.txt line 3: CAMERA_ID 7"), std::string::npos);
  std::ofstream(dir / "images.txt") << "1 2 0 0 0 0 0 100 1 a.png\n";
  EXPECT_NE(input_error([&] { io::read_colmap(dir); }).find("not a unit quaternion"), std::string::npos);
  std::ofstream(dir / "images.txt") << "1 1 0 0 0 0 0 1e999 1 a.png\n";
  EXPECT_NE(input_error([&] { io::read_colmap(dir); }).find("TZ: not a number"), std::string::npos);
  std::ofstream(dir / "images.txt") << "1 1 0 0 0 0 0 100 1 missing.png\n";
  EXPECT_NE(input_error([&] { io::read_colmap(dir); }).find("no image"), std::string::npos);
  std::ofstream(dir / "cameras.txt") << "1 PINHOLE 320 240 500 500 160 120\n";
  std::ofstream(dir / "images.txt") << "1 1 0 0 0 0 0 100 1 a.png\n";
  EXPECT_NE(input_error([&] { imported(io::read_colmap(dir), temp("bad_size")); }).find("is 640 x 480 px, the source's camera 320 x 240"),
            std::string::npos);
  fs::remove(dir / "images.txt");
  EXPECT_NE(input_error([&] { io::read_colmap(dir); }).find("images.txt: missing"), std::string::npos);

  const auto nerf = [&](const std::string& text) {
    std::ofstream(dir / "transforms.json") << text;
    return input_error([&] { io::read_nerf(dir); });
  };
  EXPECT_NE(nerf(R"({"fl_x": 500, "frames": [{"file_path": "a"}]})").find("frames[0]"), std::string::npos);
  EXPECT_NE(nerf(R"({"fl_x": 500, "frames": [{"file_path": "a", "transform_matrix": [[2,0,0,0],[0,1,0,0],[0,0,1,0]]}]})")
                .find("frames[0].transform_matrix: its rotation is not a rotation"),
            std::string::npos);
  EXPECT_NE(nerf(R"({"frames": [{"file_path": "a", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0]]}]})")
                .find("needs fl_x or camera_angle_x"),
            std::string::npos);
  EXPECT_NE(nerf(R"({"fl_x": "wide", "frames": [{"file_path": "a", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0]]}]})")
                .find("transforms.json: fl_x"),
            std::string::npos);
  EXPECT_NE(nerf(R"({"fl_x": 500, "frames": [{"file_path": "nothing", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0]]}]})")
                .find("frames[0].file_path: no image"),
            std::string::npos);
  EXPECT_NE(nerf(R"({"fl_x": 500, "frames": []})").find("frames"), std::string::npos);
  EXPECT_NE(nerf("[1, 2").find("transforms.json"), std::string::npos);
  fs::remove_all(dir);
}

// A projection list whose world is mirrored (det P[:, :3] < 0 with the scene at w > 0, as the
// Oxford dinosaur's is) has no decomposition with the scene in front of positive focal lengths:
// the import mirrors the world's z, says so, and every scene point still lands on its pixel.
TEST(ProjectionListImport, AMirroredWorldIsMirroredBackAndSaysSo) {
  const fs::path dir = temp("mirrored");
  Eigen::Matrix3d K;
  K << 800, 0, 319.5, 0, 800, 239.5, 0, 0, 1;
  std::ofstream list(dir / "P.txt");
  list.precision(17);
  std::vector<Eigen::Matrix<double, 3, 4>> Ps;
  for (int i = 0; i < 8; ++i) {
    // A ring of cameras 400 units out, looking at the origin, z up.
    const double a = 2 * std::numbers::pi * i / 8;
    const Eigen::Vector3d c(400 * std::cos(a), 400 * std::sin(a), 150);
    const Eigen::Vector3d f = (-c).normalized(), r = f.cross(Eigen::Vector3d::UnitZ()).normalized(), d = f.cross(r);
    Eigen::Matrix3d R;
    R.row(0) = r.transpose();
    R.row(1) = d.transpose();
    R.row(2) = f.transpose();
    Eigen::Matrix<double, 3, 4> P;
    P << K * R, -K * R * c;
    P.col(2) *= -1;  // the world mirrored: a scene point (x, y, z) is written (x, y, -z)
    Ps.push_back(P);
    const std::string name = "v" + std::to_string(i) + ".png";
    blank_image(dir / name, 640, 480);
    list << name;
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 4; ++col) list << " " << P(row, col);
    list << "\n";
  }
  list.close();
  io::ImportSettings s;
  s.box = Workspace{{-50, -50, -50}, {50, 50, 50}};
  const fs::path out = temp("mirrored_capture");
  const io::ImportReport r = io::import_multiview(io::read_projection_matrices(dir / "P.txt"), s, out);
  EXPECT_TRUE(r.mirrored);
  const Capture c = io::read_capture(out);
  for (size_t i = 0; i < c.views.size(); ++i) {
    const Eigen::Vector3d source_point(10, -20, -30);  // as the list writes it
    const Eigen::Vector3d x = Ps[i] * source_point.homogeneous();
    const Eigen::Vector3d capture_point(10, -20, 30);  // mirrored back
    const Eigen::Vector2d px = pixel(c, i, capture_point);
    EXPECT_LT((px - x.hnormalized()).norm(), 1e-6) << "view " << i;
    // And it lies in front of the camera.
    EXPECT_GT(transform_point(c.views[i].camera_from_world, capture_point).z(), 0.0);
  }
}
