// Silhouettes on a background that is not the black pad (engine/silhouette/background_colour.hpp),
// on rendered captures whose truth is known: the rig's nine views with the pad dressed as a
// coloured cloth with folds and a soft shadow (robot/sim/pad_look.hpp), and the multi-view rounds
// that clear what only one view takes as object.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "engine/core/reprojection.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "eval/evaluate.hpp"
#include "io/capture_io.hpp"
#include "robot/sim/capture_renderer.hpp"
#include "robot/sim/object_meshes.hpp"

using namespace beamgrasp;

namespace {

struct Scene {
  const char* object;
  sim::PoseKind pose;
  unsigned seed;
};

// The rig's capture of `scene`, its pad dressed as `look` (none: the black pad).
sim::SimCapture render(const Scene& scene, std::optional<sim::PadLook> look) {
  sim::SimRigSettings rig;
  rig.render.seed = scene.seed;
  rig.plan.laser_spacing = 4.0;  // a quarter of the frames: the views are what these tests look at
  rig.pad_look = look;
  const TriangleMesh mesh = sim::named_object(scene.object);
  return sim::simulate_capture(mesh, sim::object_pose(mesh, scene.pose, scene.seed), rig);
}

sim::PadLook cloth(cv::Vec3d colour) {
  sim::PadLook look;
  look.colour = colour;
  return look;
}

const Scene kScenes[] = {{"hexnut", sim::PoseKind::Flat, 1}, {"bracket", sim::PoseKind::Tilted, 2},
                         {"hexnut", sim::PoseKind::Random, 3}};

double model_iou(const sim::SimCapture& cap, const ModelResult& r) {
  return evaluate_model(r.beams, r.combined, r.mesh, transformed(cap.object_mesh, cap.capture.truth->world_from_object))
      .iou;
}

}  // namespace

TEST(ColourBackground, TheBlackPadKeepsThePaperPath) {
  // The bundled captures are the black pad: segmented as before, by its edges, with the sub-pixel
  // shares the contour carve reads.
  for (const char* name : {"hexnut-flat", "bracket-tilted"}) {
    const Capture c = io::read_capture(std::filesystem::path(BEAMGRASP_SOURCE_DIR) / "datasets" / name);
    const std::vector<Silhouette> s = extract_silhouettes(c, {});
    for (size_t i = 0; i < s.size(); ++i) {
      EXPECT_FALSE(s[i].by_colour) << name << " view " << i;
      EXPECT_FALSE(s[i].coverage.empty()) << name << " view " << i;
    }
  }
}

TEST(ColourBackground, ClothsOfEveryHueWithFoldsAndAShadowGiveTheTrueMask) {
  // Measured: lowest view IoU 0.936, largest boundary offset 0.54 px.
  // A blue and a green cloth under the rig's grey object: every view goes the colour way (its
  // border is not dark) and its silhouette is the exact mask to within a pixel's width of boundary.
  // (A grey cloth under a grey object leaves only brightness to tell them apart: no colour model can.)
  const cv::Vec3d colours[] = {{0.80, 0.45, 0.40}, {0.35, 0.70, 0.30}};
  double worst_iou = 1, worst_offset = 0;
  for (const Scene& scene : kScenes)
    for (const cv::Vec3d& colour : colours) {
      const sim::SimCapture cap = render(scene, cloth(colour));
      const std::vector<Silhouette> s = extract_silhouettes(cap.capture, {});
      for (size_t i = 0; i < s.size(); ++i) {
        ASSERT_TRUE(s[i].by_colour) << scene.object << " view " << i;
        EXPECT_FALSE(s[i].background.colours.empty());
        // The nut's hole, seen from above, is a candidate hole (kept filled until the laser
        // confirms it, as on the pad): taken as one here.
        const cv::Mat sil = s[i].hole_candidates.empty() ? s[i].mask : cv::Mat(s[i].mask & ~s[i].hole_candidates);
        const SilhouetteAgreement a = compare_masks(sil, cap.true_masks[i]);
        const double offset = boundary_offset_px(sil, cap.true_masks[i]);
        worst_iou = std::min(worst_iou, a.iou);
        worst_offset = std::max(worst_offset, std::abs(offset));
        EXPECT_GE(a.iou, 0.93) << scene.object << " seed " << scene.seed << " view " << i << " colour " << colour;
        EXPECT_LE(std::abs(offset), 1.0) << scene.object << " seed " << scene.seed << " view " << i << " colour " << colour;
      }
    }
  std::printf("cloths: lowest view IoU %.3f, largest boundary offset %.2f px\n", worst_iou, worst_offset);
}

TEST(ColourBackground, TheModelOnAClothIsTheModelOnThePad) {
  // The same scenes rendered on the pad and on a blue cloth: the models agree with the truth alike.
  for (const Scene& scene : kScenes) {
    const sim::SimCapture pad = render(scene, std::nullopt), blue = render(scene, cloth({0.80, 0.45, 0.40}));
    const double on_pad = model_iou(pad, build_model(pad.capture, {}));
    const ModelResult r = build_model(blue.capture, {});
    const double on_cloth = model_iou(blue, r);
    std::printf("%s seed %u: model IoU %.3f on the pad, %.3f on the cloth\n", scene.object, scene.seed, on_pad, on_cloth);
    EXPECT_GE(on_cloth, on_pad - 0.04) << scene.object << " seed " << scene.seed;
    ASSERT_EQ(r.rounds.size(), 1u);  // the cloth's views went the colour way, and had their round
  }
}

namespace {

// A stain beside the object in one view, in `colour`, 28 x 16 px just right of it and never on it:
// its mask.
cv::Mat paint_stain(sim::SimCapture& cap, size_t view, const cv::Scalar& colour) {
  cv::Mat& image = cap.capture.views[view].image;
  const cv::Rect box = cv::boundingRect(cap.true_masks[view]);
  cv::Mat stain = cv::Mat::zeros(image.size(), CV_8U);
  cv::ellipse(stain, cv::Point(box.br().x + 10, box.y + box.height / 2), cv::Size(28, 16), 0, 0, 360, 255, cv::FILLED);
  stain &= ~cap.true_masks[view];
  image.setTo(colour, stain);
  return stain;
}

// The capture modelled without the segmentation round and with it (the default), and the stained
// view's silhouette against its true mask each time.
struct StainRounds {
  ModelResult before, after;
  SilhouetteAgreement a0, a1;
};
StainRounds model_without_and_with_the_round(const sim::SimCapture& cap, size_t view) {
  ModelSettings one_pass;
  one_pass.colour_rounds = 0;
  StainRounds r{build_model(cap.capture, one_pass), build_model(cap.capture, {}), {}, {}};
  r.a0 = compare_masks(r.before.silhouettes[view].mask, cap.true_masks[view]);
  r.a1 = compare_masks(r.after.silhouettes[view].mask, cap.true_masks[view]);
  return r;
}

}  // namespace

TEST(ColourBackground, WhatOnlyOneViewTakesAsObjectIsClearedByTheOthers) {
  // A patch of another colour (a cloth fold lit differently, a stain) beside the object in one
  // view only: that view's colours cannot explain it, so its first silhouette holds it; the other
  // views' carve proves it empty, and the round clears it.
  const Scene scene{"hexnut", sim::PoseKind::Flat, 1};
  sim::SimCapture cap = render(scene, cloth({0.80, 0.45, 0.40}));
  const size_t view = 3;
  const cv::Mat stain = paint_stain(cap, view, cv::Scalar(120, 150, 170));
  const StainRounds r = model_without_and_with_the_round(cap, view);
  const ModelResult& after = r.after;
  const SilhouetteAgreement &a0 = r.a0, &a1 = r.a1;
  std::printf("stained view: extra %.3f without the round, %.3f after it (IoU %.3f -> %.3f)\n", a0.extra, a1.extra,
              a0.iou, a1.iou);
  EXPECT_GT(a0.extra, 0.05);  // the stain was taken as object: the case can fail
  // A stain near the object's grey is GrabCut's to decide (only pixels the view's own colours
  // explain are certain background): most of it goes (measured 0.120 -> 0.031).
  EXPECT_LT(a1.extra, 0.04);
  EXPECT_LT(a1.extra, a0.extra / 3);
  ASSERT_EQ(after.rounds.size(), 1u);
  EXPECT_FALSE(after.rounds[0].proven_empty[view].empty());
  // What the round proved empty covers the stain, and never the object.
  EXPECT_GT(cv::countNonZero(after.rounds[0].proven_empty[view] & stain), cv::countNonZero(stain) / 2);
  EXPECT_EQ(cv::countNonZero(after.rounds[0].proven_empty[view] & cap.true_masks[view]), 0);
}

TEST(ColourBackground, TheSegmentationIsDeterministic) {
  const sim::SimCapture cap = render(kScenes[1], cloth({0.35, 0.70, 0.30}));
  const Silhouette a = extract_silhouette(cap.capture.views[2], 2, {}), b = extract_silhouette(cap.capture.views[2], 2, {});
  EXPECT_EQ(cv::countNonZero(a.mask != b.mask), 0);
}

TEST(ColourBackground, ASkewedCameraIsRefusedByTheCaptureReader) {
  // Captures carry no skew (every projection here is fx x + cx); import resamples a skewed source.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("beamgrasp_skew_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  Capture c = io::read_capture(std::filesystem::path(BEAMGRASP_SOURCE_DIR) / "datasets" / "hexnut-flat");
  c.camera.K(0, 1) = 3.0;
  io::write_capture(c, dir);
  try {
    io::read_capture(dir);
    ADD_FAILURE() << "a skewed K was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("skew"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(ColourBackground, AStainOnThePadThatOnlyOneViewSeesIsClearedWhereThereIsNoLaser) {
  // The black pad, no laser frames (as a real photograph set on black cloth), and a grey stain
  // beside the object in one view: the pad path takes it as object (it is brighter than the pad).
  // That view fails its check against the others' carve (a solid region outside it), is segmented
  // again by colour with the proofs, and loses the stain; the other views stay on the pad path.
  const Scene scene{"hexnut", sim::PoseKind::Flat, 1};
  sim::SimCapture cap = render(scene, std::nullopt);
  cap.capture.laser.reset();
  const size_t view = 3;
  paint_stain(cap, view, cv::Scalar(90));
  const StainRounds r = model_without_and_with_the_round(cap, view);
  const ModelResult& after = r.after;
  const SilhouetteAgreement &a0 = r.a0, &a1 = r.a1;
  std::printf("stained pad view: extra %.3f without the round, %.3f after it (IoU %.3f -> %.3f)\n", a0.extra, a1.extra,
              a0.iou, a1.iou);
  EXPECT_GT(a0.extra, 0.05);
  EXPECT_LT(a1.extra, a0.extra / 3);
  ASSERT_EQ(after.rounds.size(), 1u);
  for (size_t i = 0; i < after.silhouettes.size(); ++i) {
    EXPECT_EQ(after.silhouettes[i].by_colour, i == view) << "view " << i;
    EXPECT_EQ(after.rounds[0].proven_empty[i].empty(), i != view) << "view " << i;
  }
}

TEST(ColourBackground, TheLitEdgeOfADarkClothIsClearedFromAPadViewAndTheModelStaysTheSame) {
  // The black pad, no laser frames, and in one view a thin strip of dark grey from the object to
  // the image's edge: the lit edge of a dark cloth behind the object, as in the Middlebury dino's
  // views. Too thin for the pad view's check (an opening removes it), so no round segments the
  // view again; the others' carve proves it empty and its grey is nearer the pad's than the
  // object's, so clear_dark_excess takes it out. The model is the one without the clearing.
  const Scene scene{"bracket", sim::PoseKind::Tilted, 2};
  sim::SimCapture cap = render(scene, std::nullopt);
  cap.capture.laser.reset();
  const size_t view = 4;
  cv::Mat& image = cap.capture.views[view].image;
  const cv::Rect box = cv::boundingRect(cap.true_masks[view]);
  cv::Mat strip = cv::Mat::zeros(image.size(), CV_8U);
  const int x = box.x + box.width / 2;
  cv::rectangle(strip, cv::Rect(x - 2, box.y + box.height / 2, 5, image.rows), 255, cv::FILLED);
  strip &= ~cap.true_masks[view];
  image.setTo(cv::Scalar::all(30), strip);

  ModelSettings kept;
  kept.clear_dark_excess = false;
  const ModelResult before = build_model(cap.capture, kept), after = build_model(cap.capture, {});
  const SilhouetteAgreement a0 = compare_masks(before.silhouettes[view].mask, cap.true_masks[view]);
  const SilhouetteAgreement a1 = compare_masks(after.silhouettes[view].mask, cap.true_masks[view]);
  std::printf("dark strip: extra %.4f as segmented, %.4f cleared (IoU %.3f -> %.3f)\n", a0.extra, a1.extra, a0.iou,
              a1.iou);
  const int taken = cv::countNonZero(before.silhouettes[view].mask & strip);
  EXPECT_GT(taken, cv::countNonZero(strip) / 2);  // the pad path took the strip as object: the case can fail
  EXPECT_LT(cv::countNonZero(after.silhouettes[view].mask & strip), taken / 5);
  EXPECT_TRUE(after.rounds.empty());  // no view went the colour way
  ASSERT_FALSE(after.dark_excess.before[view].empty());
  // Nothing of the object is cleared, in this view or any other, and the model is unchanged.
  for (size_t i = 0; i < after.silhouettes.size(); ++i)
    EXPECT_EQ(cv::countNonZero(before.silhouettes[i].mask & cap.true_masks[i] & ~after.silhouettes[i].mask), 0)
        << "view " << i;
  EXPECT_EQ(after.mesh.vertices, before.mesh.vertices);
  EXPECT_EQ(after.combined.intervals, before.combined.intervals);
}
