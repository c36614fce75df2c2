// The simulated rig must not lie: known solids render known areas, the truth projects inside its
// silhouettes, laser points lie on the true surface, and the objects are what the issue says.
#include <gtest/gtest.h>
#include <numbers>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "engine/laser/laser.hpp"
#include "engine/core/raycast.hpp"
#include "io/capture_io.hpp"
#include "io/mesh_io.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/renderer.hpp"
#include "robot/sim/capture_renderer.hpp"

using namespace beamgrasp;
namespace fs = std::filesystem;

namespace {
}

TEST(SimObjects, HexNutIsClosedWithTheRightVolume) {
  const TriangleMesh nut = sim::make_hex_nut();
  EXPECT_TRUE(is_closed_manifold(nut));
  // Hex prism minus hole, less the chamfers' few percent.
  const double hex = 2 * std::sqrt(3.0) * 15 * 15 * 16, hole = std::numbers::pi * 10 * 10 * 16;
  const double v = mesh_volume(nut);
  EXPECT_LT(v, hex - hole);
  EXPECT_GT(v, 0.95 * (hex - hole));
  Eigen::Vector3d lo, hi;
  mesh_bounds(nut, lo, hi);
  EXPECT_NEAR(hi.y() - lo.y(), 30.0, 1e-9);  // across flats
  EXPECT_NEAR(hi.z() - lo.z(), 16.0, 1e-9);
}

TEST(SimObjects, BracketIsTwoClosedPlatesWithHoles) {
  const TriangleMesh b = sim::make_bracket();
  const auto parts = connected_components(b);
  ASSERT_EQ(parts.size(), 2u);
  const double plate = 40 * 30 * 3 - std::numbers::pi * 16 * 3;
  for (const auto& p : parts) {
    EXPECT_TRUE(is_closed_manifold(p));
    EXPECT_NEAR(mesh_volume(p), plate, 0.01 * plate);
  }
}

TEST(SimObjects, RandomPoseIsSeededRestsOnTheTableAndStaysNearTheOrigin) {
  const TriangleMesh b = sim::make_bracket();
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const Pose p = sim::object_pose(b, sim::PoseKind::Random, seed);
    EXPECT_EQ(p, sim::object_pose(b, sim::PoseKind::Random, seed));
    EXPECT_TRUE(is_rigid(p));
    Eigen::Vector3d lo, hi;
    mesh_bounds(transformed(b, p), lo, hi);
    EXPECT_NEAR(lo.z(), 0.0, 1e-9);
    EXPECT_LE((0.5 * (lo + hi)).head<2>().norm(), 20.0 * std::sqrt(2.0) + 1e-9);
  }
}

TEST(RayScene, NormalsPointOutwardAndInsideCountsPerComponent) {
  RayScene rs;
  rs.add_mesh(sim::make_bracket(), 1);
  rs.commit();
  const RayHit h = rs.intersect(Eigen::Vector3d(0, 5, 100), -Eigen::Vector3d::UnitZ());
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t, 97.0, 1e-3);  // the horizontal plate's top at z = 3
  EXPECT_GT(h.normal.z(), 0.99);
  EXPECT_TRUE(rs.inside(Eigen::Vector3d(10, 5, 1.5)));
  EXPECT_TRUE(rs.inside(Eigen::Vector3d(10, -13.5, 20)));  // vertical plate
  EXPECT_FALSE(rs.inside(Eigen::Vector3d(0, 0, 1.5)));     // the hole
  EXPECT_FALSE(rs.inside(Eigen::Vector3d(10, 5, 10)));
}

TEST(SimRenderer, BoxTopRendersItsExpectedArea) {
  // A 40 x 30 x 10 box straight below a distortion-free camera at 300 mm: the silhouette is the
  // top face, (40 f / 290) x (30 f / 290) px.
  const sim::SimScene scene(sim::make_box(40, 30, 10));
  const CameraModel cam = default_camera(false);
  const Pose pose = look_at(Eigen::Vector3d(0, 0, 300), Eigen::Vector3d::Zero());
  sim::RenderSettings rs;
  rs.noise_sigma = 0;
  rs.supersample = 4;
  rs.led_in_camera = Eigen::Vector3d::Zero();  // no LED shadow beside the box
  const cv::Mat img = scene.render_gray(cam, pose, rs);
  // With 16 samples a pixel, a pixel is more than half covered when its grey exceeds the midpoint
  // between the pad's grey just outside the box and the face's just inside it.
  const double pad = img.at<uint8_t>(240, 230), face = img.at<uint8_t>(240, 250);
  ASSERT_GT(face - pad, 100);
  double area = 0;
  for (int v = 170; v < 310; ++v)
    for (int u = 225; u < 415; ++u) area += img.at<uint8_t>(v, u) > 0.5 * (pad + face);
  const double expected = (40 * cam.fx() / 290.0) * (30 * cam.fy() / 290.0);
  EXPECT_NEAR(area, expected, 0.01 * expected);
}

TEST(SimRenderer, SphereRendersItsExpectedArea) {
  const double r = 20, range = 300;
  const sim::SimScene scene(sim::make_sphere(r, Eigen::Vector3d(0, 0, r), 5));
  const CameraModel cam = default_camera(false);
  const Pose pose = look_at(Eigen::Vector3d(0, 0, r + range), Eigen::Vector3d(0, 0, r));
  const cv::Mat mask = scene.render_mask(cam, pose);
  const double rho = cam.fx() * std::tan(std::asin(r / range));
  const double expected = std::numbers::pi * rho * rho;
  EXPECT_NEAR(cv::countNonZero(mask), expected, 0.01 * expected);
}

namespace {

// Every truth vertex projects (with the lens distortion) onto the view's true silhouette.
void expect_truth_inside_silhouettes(const sim::SimCapture& sim) {
  const TriangleMesh placed = transformed(sim.object_mesh, sim.capture.truth->world_from_object);
  for (size_t i = 0; i < sim.capture.views.size(); ++i) {
    cv::Mat grown;
    cv::dilate(sim.true_masks[i], grown, cv::Mat());  // vertices on the rim may round outward
    int outside = 0;
    for (const auto& v : placed.vertices) {
      const auto uv = project(sim.capture.camera, sim.capture.views[i].camera_from_world, v);
      ASSERT_TRUE(uv);
      const int u = int(std::lround(uv->x())), w = int(std::lround(uv->y()));
      if (u < 0 || w < 0 || u >= grown.cols || w >= grown.rows || !grown.at<uint8_t>(w, u)) ++outside;
    }
    EXPECT_EQ(outside, 0) << "view " << i;
    // The rendered grey image agrees with the true mask: the object is bright on the black pad.
    cv::Mat fg;
    cv::threshold(sim.capture.views[i].image, fg, 25, 255, cv::THRESH_BINARY);
    cv::Mat disagree;
    cv::bitwise_xor(fg, sim.true_masks[i], disagree);
    EXPECT_LT(cv::countNonZero(disagree), 0.15 * cv::countNonZero(sim.true_masks[i])) << "view " << i;
  }
}

// Laser points lie on the true surface: each is where its line of sight first meets the scene.
void expect_laser_on_true_surface(const sim::SimCapture& sim, size_t min_points) {
  const TriangleMesh placed = transformed(sim.object_mesh, sim.capture.truth->world_from_object);
  RayScene truth;
  truth.add_mesh(placed, 1);
  truth.commit();
  const LaserSurface surf = extract_laser_surface(sim.capture);
  ASSERT_GE(surf.surface.size(), min_points);
  std::vector<double> err;
  for (const auto& p : surf.surface) {
    const Eigen::Vector3d d = (p.world - p.camera_centre).normalized();
    const RayHit h = truth.intersect(p.camera_centre, d);
    if (!h.hit) {
      err.push_back(1e9);
      continue;
    }
    err.push_back(std::abs(h.t - (p.world - p.camera_centre).norm()) * std::abs(h.normal.dot(d)));
  }
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() / 2], 0.05) << "median distance to the true surface, mm";
  // Where the stripe straddles an edge or a chamfer its centroid mixes two faces: the tail.
  EXPECT_LT(err[size_t(0.95 * (err.size() - 1))], 0.5) << "95th percentile, mm";
}

}  // namespace

TEST(SimRig, HexNutTiltedTruthProjectsInsideAndLaserLiesOnIt) {
  sim::SimRigSettings s;
  s.plan.laser_spacing = 2.0;
  const TriangleMesh nut = sim::make_hex_nut();
  const sim::SimCapture sim = sim::simulate_capture(nut, sim::object_pose(nut, sim::PoseKind::Tilted, 1), s);
  ASSERT_EQ(sim.capture.views.size(), 9u);
  expect_truth_inside_silhouettes(sim);
  expect_laser_on_true_surface(sim, 500);
}

TEST(SimRig, DeterministicForASeed) {
  sim::SimRigSettings s;
  s.plan.azimuths_deg = {40};
  s.plan.laser_spacing = 10.0;
  const TriangleMesh b = sim::make_bracket();
  const Pose p = sim::object_pose(b, sim::PoseKind::Random, 3);
  const auto a = sim::simulate_capture(b, p, s), c = sim::simulate_capture(b, p, s);
  for (size_t i = 0; i < a.capture.views.size(); ++i)
    EXPECT_EQ(cv::norm(a.capture.views[i].image, c.capture.views[i].image, cv::NORM_INF), 0.0);
  for (size_t i = 0; i < a.capture.laser->frames.size(); ++i)
    EXPECT_EQ(cv::norm(a.capture.laser->frames[i].image, c.capture.laser->frames[i].image, cv::NORM_INF), 0.0);
}

TEST(SimRig, MeshFileTheProjectHasNeverSeen) {
  // A torus written as an OBJ file by hand: read through the mesh reader, rendered, checked.
  const fs::path dir = fs::temp_directory_path() / ("beamgrasp-torus-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path obj = dir / "torus.obj";
  {
    std::ofstream out(obj);
    const int nu = 48, nv = 24;
    const double R = 18, r = 6;
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
        out << "v " << (R + r * std::cos(v)) * std::cos(u) << " " << (R + r * std::cos(v)) * std::sin(u) << " "
            << r + r * std::sin(v) << "\n";
      }
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        const int a = i * nv + j + 1, b = ((i + 1) % nu) * nv + j + 1, c = ((i + 1) % nu) * nv + (j + 1) % nv + 1,
                  d = i * nv + (j + 1) % nv + 1;
        out << "f " << a << " " << b << " " << c << " " << d << "\n";  // quads: the reader triangulates
      }
  }
  const TriangleMesh torus = io::read_mesh(obj);
  EXPECT_EQ(torus.triangles.size(), 48u * 24u * 2u);
  EXPECT_TRUE(is_closed_manifold(torus));
  sim::SimRigSettings s;
  s.plan.laser_spacing = 2.0;
  const sim::SimCapture sim = sim::simulate_capture(torus, sim::object_pose(torus, sim::PoseKind::Random, 5), s);
  expect_truth_inside_silhouettes(sim);
  expect_laser_on_true_surface(sim, 300);
  // Written and read back through the spec's reader.
  sim::write_sim_capture(sim, dir / "capture");
  const Capture back = io::read_capture(dir / "capture");
  EXPECT_EQ(back.views.size(), 9u);
  EXPECT_EQ(back.laser->frames.size(), sim.capture.laser->frames.size());
  const TriangleMesh truth_back = io::read_mesh(dir / "capture" / back.truth->mesh_file);
  EXPECT_NEAR(mesh_volume(truth_back), mesh_volume(torus), 1e-3 * mesh_volume(torus));
  fs::remove_all(dir);
}
