// The contour carve (kernels/contour_carve.hpp): its answers against the lattice reference on every
// bundled capture and on random distorted scenes, exact answers where the lattice cannot resolve
// the feature, the pencil's hard cases (vanishing point in the image, beams through the camera
// centre, outside_image keep), and the boundary's contract.
#include <gtest/gtest.h>
#include <numbers>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "engine/carve/beam_volume.hpp"
#include "engine/carve/view_contour.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "io/capture_io.hpp"
#include "tests/engine/boundary_checks.hpp"
#include "tests/kernels/random_scene.hpp"
#include "tests/kernels/variants.hpp"

using namespace beamgrasp;

namespace {

std::vector<double> ends(const BeamData& d, int b) { return std::vector<double>(d.of(b), d.of(b) + 2 * d.count[b]); }

double nearest(const std::vector<double>& v, double x) {
  double best = 1e300;
  for (double y : v) best = std::min(best, std::abs(x - y));
  return best;
}

struct Carved {
  BeamData lattice, contour;
  std::vector<char> unresolved;  // beams with more pieces than a beam holds in some view
};

// Both carves, beam by beam through the kernels, noting where the lattice gave up.
Carved carve_both(const BeamModel& m, const std::vector<std::pair<CameraModel, Pose>>& views,
                  const std::vector<cv::Mat>& masks, OutsideImage outside, bool single) {
  Carved c{BeamData(m), BeamData(m), std::vector<char>(size_t(m.beam_count()), 0)};
  const kernels::KernelSet& k = kernels::active_kernels();
  for (size_t i = 0; i < views.size(); ++i) {
    const kernels::SilhouetteView sv = kernel_view(views[i].first, views[i].second, masks[i], outside);
    const ViewContour vc = view_contour(views[i].first, views[i].second, masks[i], outside, m, 1.0);
    for (int b = 0; b < m.beam_count(); ++b) {
      const kernels::BeamLine line = m.line(b);
      double out[2 * BeamData::kMaxIntervals];
      int n = 0;
      if (c.lattice.count[b] > 0) {
        kernels::IntervalBuffer carved{out, BeamData::kMaxIntervals};
        if (kernels::carve_beam_with(k.lattice_test, sv, line, {c.lattice.of(b), c.lattice.count[b]},
                                     {0.02, single != 0}, carved) == kernels::kCarveOk) {
          n = carved.count;
          std::copy(out, out + 2 * n, c.lattice.of(b));
          c.lattice.count[b] = n;
        } else {
          c.unresolved[size_t(b)] = 1;
        }
      }
      if (c.contour.count[b] > 0) {
        EXPECT_EQ(kernels::carve_beam_contour_ref(vc.pencil(line.axis), line, c.contour.of(b), c.contour.count[b],
                                                  single, out, BeamData::kMaxIntervals, &n),
                  kernels::kCarveOk);
        std::copy(out, out + 2 * n, c.contour.of(b));
        c.contour.count[b] = n;
        // At capacity the contour carve has closed its narrowest gaps, which the lattice, stepping
        // over slivers, may not have needed to: no longer comparable.
        if (n == BeamData::kMaxIntervals) c.unresolved[size_t(b)] = 1;
      }
    }
  }
  return c;
}

// Full mode: both agree at every lattice point (away from ends) and every lattice end lies near a
// contour end. Paper mode: the contour's one interval contains the lattice's (it also finds the
// slivers at the extremes that the lattice steps over).
void expect_agreement(const BeamModel& m, const Carved& k, bool single, const std::string& what) {
  long points = 0, disagree = 0, uncovered = 0, unresolved = 0;
  double worst_end = 0;
  constexpr double tol = 0.021;
  for (int b = 0; b < m.beam_count(); ++b) {
    if (k.unresolved[size_t(b)]) {
      ++unresolved;
      continue;
    }
    const auto ec = ends(k.contour, b);
    for (double s = m.axis_lo(b); s <= m.axis_hi(b); s += m.lattice_step) {
      ++points;
      const bool a = k.lattice.contains(b, s), c = k.contour.contains(b, s);
      if (nearest(ec, s) <= tol) continue;
      disagree += a != c;
      uncovered += a && !c;
    }
    // A lattice interval under twice the tolerance can be an artefact of its own: two views' ends,
    // each put up to refine_tol on the side of keeping, overlapping where the boundaries meet.
    if (!single)
      for (int i = 0; i < k.lattice.count[b]; ++i) {
        const double* iv = k.lattice.of(b) + 2 * i;
        if (iv[1] - iv[0] <= 2 * tol) continue;
        worst_end = std::max({worst_end, nearest(ec, iv[0]), nearest(ec, iv[1])});
      }
  }
  EXPECT_GT(points, 1000) << what;
  EXPECT_LT(unresolved, m.beam_count() / 50) << what;
  if (single) {
    EXPECT_EQ(uncovered, 0) << what;
  } else {
    EXPECT_EQ(disagree, 0) << what;
    EXPECT_LE(worst_end, m.lattice_step) << what;
  }
}

}  // namespace

TEST(ContourCarve, AgreesWithTheLatticeOnEveryBundledCapture) {
  for (const char* name : {"hexnut-flat", "hexnut-tilted", "bracket-flat", "bracket-tilted"}) {
    const Capture c = io::read_capture(std::string(BEAMGRASP_SOURCE_DIR) + "/datasets/" + name);
    const std::vector<Silhouette> sil = extract_silhouettes(c, {});
    std::vector<std::pair<CameraModel, Pose>> views;
    std::vector<cv::Mat> masks;
    for (size_t i = 0; i < c.views.size(); ++i) {
      views.emplace_back(c.camera_of(c.views[i]), c.views[i].camera_from_world);
      masks.push_back(sil[i].mask);
    }
    const BeamModel m = make_beam_model(c.workspace, 2.0);
    const Carved k = carve_both(m, views, masks, c.outside_image, false);
    expect_agreement(m, k, false, std::string(name) + " full");
    EXPECT_GT(k.contour.non_empty(), 100) << name;
    // Paper mode, view by view from whole beams. (Over several views the two part by design: the
    // lattice looks up to one step beyond the current span for inside points; the contour carve
    // stays within it.)
    for (size_t i = 0; i < views.size(); ++i) {
      const Carved one = carve_both(m, {views[i]}, {masks[i]}, c.outside_image, true);
      expect_agreement(m, one, true, std::string(name) + " paper, view " + std::to_string(i));
    }
  }
}

TEST(ContourCarve, AgreesWithTheLatticeOnRandomDistortedScenes) {
  // Random lens, random discs, cameras all round (vanishing points in and out of the image), carve
  // and keep.
  for (unsigned seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    std::vector<std::uint8_t> buf;
    const CameraModel cam = test::random_camera_and_discs(rng, {150, 100, 20, 60}, buf);
    const cv::Mat mask = cv::Mat(480, 640, CV_8U, buf.data()).clone();
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<std::pair<CameraModel, Pose>> views;
    std::vector<cv::Mat> masks;
    for (int v = 0; v < 4; ++v) {
      const double az = std::numbers::pi * u(rng), el = 0.2 + 1.3 * std::abs(u(rng)), r = 250 + 100 * std::abs(u(rng));
      const Eigen::Vector3d eye(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az), r * std::sin(el));
      views.emplace_back(cam, look_at(eye, Eigen::Vector3d(5 * u(rng), 5 * u(rng), 30)));
      masks.push_back(mask);
    }
    Workspace ws;
    const BeamModel m = make_beam_model(ws, 3.0);
    for (OutsideImage outside : {OutsideImage::Carve, OutsideImage::Keep}) {
      const Carved k = carve_both(m, views, masks, outside, false);
      expect_agreement(m, k, false, "seed " + std::to_string(seed));
    }
  }
}

TEST(ContourCarve, KeepsASliverTheLatticeStepsOver) {
  // Camera 100 mm above the beam: a pixel is 0.087 mm wide there, under the 0.2 mm lattice step.
  // One set column of pixels, u = 400: the exact interval is that pixel square's shadow on the beam,
  // x = (u +- 0.5 - cx) * depth / fx.
  const CameraModel cam = default_camera(false);
  const Pose pose = look_at(Eigen::Vector3d(0, 0, 110), Eigen::Vector3d(0, 0, 0));
  cv::Mat mask(480, 640, CV_8U, cv::Scalar(0));
  mask.col(400).setTo(255);
  const kernels::BeamLine beam{{0, 0, 10}, 0, -60, 0.2};
  const double depth = 100;
  // The camera's image x runs along world -x or +x, as look_at chose: find which.
  const auto px = project(cam, pose, Eigen::Vector3d(1, 0, 10));
  ASSERT_TRUE(px);
  const double sign = px->x() > cam.cx() ? 1 : -1;
  const double a = sign * (399.5 - cam.cx()) * depth / cam.fx(), b = sign * (400.5 - cam.cx()) * depth / cam.fx();
  const double lo = std::min(a, b), hi = std::max(a, b);
  Workspace ws;
  const BeamModel m = make_beam_model(ws, 2.0);
  const ViewContour contour = view_contour(cam, pose, mask, OutsideImage::Carve, m, 1.0);
  const double in[] = {-60, 60};
  double out[32];
  int n = 0;
  ASSERT_EQ(kernels::carve_beam_contour_ref(contour.pencil(0), beam, in, 1, 0, out, 16, &n), kernels::kCarveOk);
  ASSERT_EQ(n, 1);
  EXPECT_NEAR(out[0], lo, 1e-9);
  EXPECT_NEAR(out[1], hi, 1e-9);
  // The lattice, stepping 0.2 mm, finds at most one point of it, and none where it falls between.
  const kernels::SilhouetteView sv = kernel_view(cam, pose, mask, OutsideImage::Carve);
  double lat[32];
  kernels::IntervalBuffer lattice{lat, 16};
  kernels::carve_beam_ref(sv, beam, {in, 1}, {}, lattice);
  EXPECT_LE(lattice.count, 1);
}

TEST(ContourCarve, VanishingPointInsideTheImage) {
  // Looking along +x: the x beams point into the camera, and their vanishing point is the image
  // centre, inside a disc of set pixels. A beam 10 mm off the optical axis enters the disc (radius
  // 60 px) where its image comes within 60 px of the centre: depth > 1150 * 10 / 60 = 192 mm.
  const CameraModel cam = default_camera(false);
  const Pose pose = look_at(Eigen::Vector3d(-200, 0, 40), Eigen::Vector3d(0, 0, 40));
  cv::Mat mask(480, 640, CV_8U, cv::Scalar(0));
  cv::circle(mask, cv::Point(320, 240), 60, cv::Scalar(255), -1);
  Workspace ws;
  const BeamModel m = make_beam_model(ws, 2.0);
  const ViewContour contour = view_contour(cam, pose, mask, OutsideImage::Carve, m, 1.0);
  const kernels::SilhouetteView sv = kernel_view(cam, pose, mask, OutsideImage::Carve);
  for (double off : {10.0, -7.0, 3.0, 0.0}) {
    const kernels::BeamLine beam{{0, off, 40}, 0, -60, 0.2};
    const double in[] = {-60, 60};
    double a[32], b[32];
    int na = 0, nb = 0;
    ASSERT_EQ(kernels::carve_beam_contour_ref(contour.pencil(0), beam, in, 1, 0, a, 16, &nb), kernels::kCarveOk);
    kernels::IntervalBuffer lattice{b, 16};
    kernels::carve_beam_ref(sv, beam, {in, 1}, {}, lattice);
    na = lattice.count;
    ASSERT_EQ(na, nb) << "offset " << off;
    for (int i = 0; i < 2 * na; ++i) EXPECT_NEAR(a[i], b[i], 0.021) << "offset " << off;
  }
  // Off 0: the beam runs through the camera centre and is seen as its vanishing point alone, which
  // is inside: kept whole.
  const kernels::BeamLine axis_beam{{0, 0, 40}, 0, -60, 0.2};
  const double in[] = {-60, 60};
  double a[4];
  int n = 0;
  kernels::carve_beam_contour_ref(contour.pencil(0), axis_beam, in, 1, 0, a, 2, &n);
  ASSERT_EQ(n, 1);
  EXPECT_EQ(a[0], -60);
  EXPECT_EQ(a[1], 60);
}

TEST(ContourCarve, OutsideImageKeepKeepsWhatLeavesTheImage) {
  // A camera that sees only part of the workspace: with keep, a beam leaving the image keeps its
  // part off the image; with carve, it loses it.
  const CameraModel cam = default_camera(false);
  const Pose pose = look_at(Eigen::Vector3d(0, 0, 150), Eigen::Vector3d(0, 0, 0));
  cv::Mat mask(480, 640, CV_8U, cv::Scalar(0));
  Workspace ws;
  const BeamModel m = make_beam_model(ws, 2.0);
  const kernels::BeamLine beam{{0, 0, 10}, 0, -60, 0.2};
  const double in[] = {-60, 60};
  for (OutsideImage outside : {OutsideImage::Carve, OutsideImage::Keep}) {
    const ViewContour contour = view_contour(cam, pose, mask, outside, m, 1.0);
    double out[32];
    int n = 0;
    kernels::carve_beam_contour_ref(contour.pencil(0), beam, in, 1, 0, out, 16, &n);
    if (outside == OutsideImage::Carve) {
      EXPECT_EQ(n, 0);
    } else {
      // The image spans x = +-(320 * 140 / 1150) = +-38.96 mm at this depth (its border lies 320 px
      // each side of cx = 319.5): kept beyond.
      ASSERT_EQ(n, 2);
      EXPECT_EQ(out[0], -60);
      EXPECT_NEAR(out[1], -320 * 140 / 1150.0, 1e-9);
      EXPECT_NEAR(out[2], 320 * 140 / 1150.0, 1e-9);
      EXPECT_EQ(out[3], 60);
    }
  }
}

TEST(ContourCarve, BoundarySegmentsCloseIntoCurves) {
  // Every end point is met by an even number of segments, with identical coordinates, also at
  // checkerboard corners and along the image border, in both outside modes.
  std::mt19937 rng(7);
  cv::Mat mask(60, 80, CV_8U);
  cv::randu(mask, 0, 2);
  mask *= 255;
  for (OutsideImage outside : {OutsideImage::Carve, OutsideImage::Keep}) {
    for (int run : {1, 3, 1 << 30}) {
      const BoundarySegments s = pixel_boundary(mask, outside, run);
      // The segments run along the pixel grid: their length is their run.
      testing_checks::expect_closed_curves(s, run, "run " + std::to_string(run));
      EXPECT_GT(s.size(), 100u);
    }
  }
}

TEST(ContourCarve, LongestStraightRunBoundsTheLensBend) {
  // No lens: any run. The bundled rig's lens (k1 = -0.12): runs short enough that the chord stays
  // within 0.005 px, but not single pixels.
  EXPECT_GT(ViewContour::longest_straight_run(default_camera(false)), 1 << 20);
  const int run = ViewContour::longest_straight_run(default_camera(true));
  EXPECT_GE(run, 2);
  EXPECT_LE(run, 512);
}

class ContourVariant : public ::testing::TestWithParam<const kernels::KernelSet*> {};

TEST_P(ContourVariant, EqualsTheReferenceBitForBit) {
  const kernels::KernelSet& k = *GetParam();
  const kernels::KernelSet& reference = *kernels::find_kernel_set("reference");
  // Each SIMD set brings its own undistortion of the boundary (the side test is still the
  // reference's, kernels/dispatch.cpp says why): a set that fell back to the reference would
  // compare the reference with itself.
  if (&k != &reference) EXPECT_NE(k.undistort_normalised, kernels::undistort_normalised_ref) << k.name;
  // The bundled tilted bracket (its lens has distortion), at the sub-pixel boundary the model
  // carves by, each set preparing its own views.
  const Capture c = io::read_capture(std::string(BEAMGRASP_SOURCE_DIR) + "/datasets/bracket-tilted");
  ASSERT_TRUE(c.camera.has_distortion());
  SilhouetteSettings ss;
  ss.coverage = true;
  const std::vector<Silhouette> sil = extract_silhouettes(c, ss);
  const BeamModel m = make_beam_model(c.workspace, 2.0);
  CarveSettings ref, var;
  ref.kernels = &reference;
  var.kernels = &k;
  BeamData a(m), b(m);
  for (size_t i = 0; i < c.views.size(); ++i) {
    const CameraModel& cam = c.camera_of(c.views[i]);
    const ViewContour va = view_contour(cam, c.views[i].camera_from_world, sil[i].mask, c.outside_image, m, 1.0,
                                        sil[i].coverage, reference);
    const ViewContour vb = view_contour(cam, c.views[i].camera_from_world, sil[i].mask, c.outside_image, m, 1.0,
                                        sil[i].coverage, k);
    ASSERT_EQ(va.segments(), vb.segments());
    for (int axis = 0; axis < 2; ++axis)
      for (size_t e = 0; e < va.segments(); ++e)
        ASSERT_TRUE(va.pencil(axis).x0[e] == vb.pencil(axis).x0[e] && va.pencil(axis).y1[e] == vb.pencil(axis).y1[e])
            << k.name << " view " << i << " segment " << e;
    carve_view_contour(m, va, ref, a);
    carve_view_contour(m, vb, var, b);
  }
  ASSERT_EQ(a.count, b.count) << k.name;
  for (int beam = 0; beam < m.beam_count(); ++beam)
    ASSERT_TRUE(std::equal(a.of(beam), a.of(beam) + 2 * a.count[beam], b.of(beam))) << k.name << " beam " << beam;
}

INSTANTIATE_TEST_SUITE_P(Supported, ContourVariant, ::testing::ValuesIn(beamgrasp::test::supported_variants()),
                         beamgrasp::test::VariantName{});



