#include "app/debug_pictures.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "engine/core/reprojection.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "engine/observe/surface_evidence.hpp"
#include "io/capture_io.hpp"
#include "io/image_file.hpp"
#include "io/json_fields.hpp"
#include "io/multiview_import.hpp"
#include "io/output_folder.hpp"

namespace beamgrasp::app {

namespace fs = std::filesystem;

namespace {

cv::Mat colour_copy(const cv::Mat& img) {
  cv::Mat out;
  if (img.channels() == 1) cv::cvtColor(img, out, cv::COLOR_GRAY2BGR);
  else out = img.clone();
  return out;
}

void draw_outline(cv::Mat& img, const cv::Mat& mask, const cv::Scalar& colour) {
  if (mask.empty()) return;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  cv::drawContours(img, contours, -1, colour, 1, cv::LINE_8);
}

// The view with the model's facets painted by their evidence (far ones first, so near ones paint
// over them): laser green, silhouette yellow, none red.
cv::Mat evidence_picture(const View& view, const CameraModel& cam, const TriangleMesh& mesh, const SurfaceEvidence& ev) {
  cv::Mat img = colour_copy(view.image), overlay = img.clone();
  const Eigen::Vector3d eye = camera_centre(view.camera_from_world);
  std::vector<std::pair<double, size_t>> order;
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    order.emplace_back(-(mesh.vertices[size_t(mesh.triangles[f][0])] - eye).norm(), f);
  std::sort(order.begin(), order.end());
  for (const auto& [d, f] : order) {
    const Evidence e = ev.facets[f];
    const cv::Scalar colour = e == Evidence::Laser ? cv::Scalar(0, 200, 0)
                              : e == Evidence::Silhouette ? cv::Scalar(0, 220, 255) : cv::Scalar(0, 0, 255);
    std::vector<cv::Point> pts;
    for (int k = 0; k < 3; ++k) {
      const auto uv = project(cam, view.camera_from_world, mesh.vertices[size_t(mesh.triangles[f][k])]);
      if (!uv) break;
      pts.emplace_back(int(std::lround(uv->x())), int(std::lround(uv->y())));
    }
    if (pts.size() == 3) cv::fillConvexPoly(overlay, pts, colour);
  }
  cv::addWeighted(overlay, 0.6, img, 0.4, 0, img);
  return img;
}

void write(const fs::path& file, const cv::Mat& img) {
  io::write_png_file(file, img);
}

// A view segmented by colour: the pixels its background colours explain dimmed and tinted
// magenta, and a strip along the top with one swatch per colour, as wide as its share.
cv::Mat background_picture(const View& view, const Silhouette& sil, const SilhouetteSettings& s) {
  cv::Mat img = colour_copy(view.image);
  const cv::Mat explained = background_pixels(img, sil.background, s.colour);
  cv::Mat tint = img.clone();
  tint.setTo(cv::Scalar(255, 0, 255), explained);
  cv::addWeighted(tint, 0.35, img, 0.65, 0, tint);
  tint.copyTo(img, explained);
  int x = 0;
  const int strip = std::max(8, img.rows / 24);
  for (const BackgroundColour& c : sil.background.colours) {
    const int w = std::max(2, int(std::lround(c.share * img.cols)));
    cv::rectangle(img, cv::Rect(x, 0, std::min(w, img.cols - x), strip), cv::Scalar(c.mean[0], c.mean[1], c.mean[2]),
                  cv::FILLED);
    x += w;
  }
  return img;
}

// What a round of the multi-view segmentation did to one view: what it proved empty shaded blue,
// the silhouette before it (grey line) and after it (green), the pixels it took away red and those
// it added yellow.
cv::Mat round_picture(const View& view, const cv::Mat& before, const cv::Mat& proven_empty, const cv::Mat& after) {
  cv::Mat img = colour_copy(view.image), shade = img.clone();
  shade.setTo(cv::Scalar(255, 128, 0), proven_empty);
  cv::addWeighted(shade, 0.3, img, 0.7, 0, img);
  img.setTo(cv::Scalar(0, 0, 255), before & ~after);
  img.setTo(cv::Scalar(0, 220, 255), after & ~before);
  draw_outline(img, before, {160, 160, 160});
  draw_outline(img, after, {0, 255, 0});
  return img;
}

}  // namespace

void write_debug_pictures(const fs::path& dir, const std::string& capture_dir, const Capture& capture,
                          const ModelResult& r, const ModelSettings& settings) {
  // Replaced as a whole, and only when it holds pictures of ours (pictures.txt) or is empty: a
  // mistyped --debug must not remove a capture or anything else.
  io::OutputFolder folder(dir, {"pictures.txt"});
  const fs::path tmp = folder.path();
  fs::create_directories(tmp / "views");
  {
    for (size_t i = 0; i < capture.views.size() && i < r.silhouettes.size(); ++i) {
      const Silhouette& sil = r.silhouettes[i];
      cv::Mat img = colour_copy(capture.views[i].image);
      if (!sil.hole_candidates.empty()) {
        draw_outline(img, sil.hole_candidates & sil.mask, {0, 220, 255});   // kept: yellow
        draw_outline(img, sil.hole_candidates & ~sil.mask, {0, 0, 255});    // carved: red
      }
      // The outer boundary (holes excluded) in green.
      cv::Mat outer = sil.mask.clone();
      if (!sil.hole_candidates.empty()) outer |= sil.hole_candidates;
      draw_outline(img, outer, {0, 255, 0});
      // The model reprojected, in blue: where it parts from the green line, the other views (or
      // the laser) carved what this one sees, or kept what it does not.
      draw_outline(img, reproject_mesh(r.mesh, capture.camera_of(capture.views[i]), capture.views[i].camera_from_world),
                   {255, 128, 0});
      char name[32];
      std::snprintf(name, sizeof name, "%02zu.png", i);
      write(tmp / "views" / name, img);
    }
    // The background colours of the views segmented by colour, and what each round changed.
    for (size_t i = 0; i < capture.views.size() && i < r.silhouettes.size(); ++i) {
      if (!r.silhouettes[i].by_colour) continue;
      fs::create_directories(tmp / "background");
      char name[32];
      std::snprintf(name, sizeof name, "%02zu.png", i);
      write(tmp / "background" / name, background_picture(capture.views[i], r.silhouettes[i], settings.silhouettes));
    }
    for (size_t k = 0; k < r.rounds.size(); ++k) {
      const SegmentationRound& round = r.rounds[k];
      // Each round's result is the next round's start, and the last one's is the final silhouette.
      for (size_t i = 0; i < round.proven_empty.size() && i < r.silhouettes.size(); ++i) {
        if (round.proven_empty[i].empty()) continue;
        const cv::Mat& after = k + 1 < r.rounds.size() && !r.rounds[k + 1].before[i].empty() ? r.rounds[k + 1].before[i]
                                                                                            : r.silhouettes[i].mask;
        fs::create_directories(tmp / "rounds");
        char name[40];
        std::snprintf(name, sizeof name, "%d_%02zu.png", int(k + 1), i);
        write(tmp / "rounds" / name, round_picture(capture.views[i], round.before[i], round.proven_empty[i], after));
      }
    }
    // What clear_dark_excess took from the pad views' silhouettes, drawn as a round.
    for (size_t i = 0; i < r.dark_excess.proven_empty.size() && i < r.silhouettes.size(); ++i) {
      if (r.dark_excess.proven_empty[i].empty()) continue;
      fs::create_directories(tmp / "cleared");
      char name[32];
      std::snprintf(name, sizeof name, "%02zu.png", i);
      write(tmp / "cleared" / name, round_picture(capture.views[i], r.dark_excess.before[i], r.dark_excess.proven_empty[i],
                                                  r.silhouettes[i].mask));
    }
    // Views held out under truth/ (an import's --leave-out): their own silhouette and the model.
    std::vector<std::string> names;
    const std::vector<View> held = io::read_held_out_views(capture_dir, &names);
    for (size_t i = 0; i < held.size(); ++i) {
      cv::Mat img = colour_copy(held[i].image);
      const cv::Mat sil = !held[i].mask.empty() ? held[i].mask : extract_silhouette(held[i], i, {}).mask;
      draw_outline(img, sil, {0, 255, 0});
      draw_outline(img, reproject_mesh(r.mesh, *held[i].camera, held[i].camera_from_world), {255, 128, 0});
      write(tmp / "views" / ("held_out_" + fs::path(names[i]).stem().string() + ".png"), img);
    }
    // What each part of the model rests on (engine/observe/surface_evidence.hpp), over every view.
    fs::create_directories(tmp / "evidence");
    EvidenceSettings es;
    es.beam_size = r.beams.beam_size;
    const SurfaceEvidence ev = surface_evidence(r.mesh, capture, r.silhouettes, r.laser, es);
    for (size_t i = 0; i < capture.views.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%02zu.png", i);
      write(tmp / "evidence" / name, evidence_picture(capture.views[i], capture.camera_of(capture.views[i]), r.mesh, ev));
    }
    if (capture.laser && !capture.laser->frames.empty()) {
      fs::create_directories(tmp / "laser");
      std::vector<std::vector<const LaserPoint*>> by_frame(capture.laser->frames.size());
      for (const auto* set : {&r.laser.surface, &r.laser.table})
        for (const LaserPoint& p : *set)
          if (p.frame >= 0 && size_t(p.frame) < by_frame.size()) by_frame[size_t(p.frame)].push_back(&p);
      for (size_t f = 0; f < capture.laser->frames.size(); ++f) {
        const cv::Mat frame = capture.laser->frames[f].image.empty() ? io::load_laser_frame(capture_dir, capture, f)
                                                                     : capture.laser->frames[f].image;
        cv::Mat img = colour_copy(frame);
        for (const LaserPoint* p : by_frame[f]) {
          const bool table = p->world.z() < 1.0;
          img.at<cv::Vec3b>(std::clamp(int(std::lround(p->v)), 0, img.rows - 1), std::clamp(int(std::lround(p->u)), 0, img.cols - 1)) =
              table ? cv::Vec3b(255, 0, 255) : cv::Vec3b(255, 255, 0);
        }
        char name[32];
        std::snprintf(name, sizeof name, "%03zu.png", f);
        write(tmp / "laser" / name, img);
      }
    }
    io::write_text_atomically((tmp / "pictures.txt").string(),
                              "beamgrasp model --debug: views/NN.png, the silhouette boundary (green), the model "
                              "reprojected (blue), candidate holes kept (yellow) and carved (red); views/held_out_*.png "
                              "the same for views held out under truth/; evidence/NN.png, the model's facets by what they rest on: "
                              "laser-observed (green), on a silhouette cone (yellow), neither (red); background/NN.png, for views "
                              "segmented by colour, the pixels their background colours explain (magenta) and the colours "
                              "as swatches along the top; rounds/K_NN.png, what round K of the multi-view segmentation did "
                              "to view NN: proven empty (blue shade), before (grey line), after (green), removed (red), "
                              "added (yellow); cleared/NN.png, the same for what a pad view lost as proven empty and darker "
                              "than the object (clear_dark_excess); laser/NNN.png, each frame's points on the "
                              "object (cyan) and on the table (magenta).\n");
  }
  folder.commit();
}

void write_scene_pictures(const std::filesystem::path& dir, const sim::SceneRunOutcome& o) {
  io::OutputFolder folder(dir, {"pictures.txt"});
  const cv::Scalar palette[] = {{0, 200, 255}, {255, 128, 0}, {0, 255, 0}, {255, 0, 255}, {0, 0, 255}, {255, 255, 0}};
  for (size_t a = 0; a < o.attempts.size(); ++a) {
    const robot::SceneAttempt& at = o.attempts[a].cycle;
    const Capture& c = at.cycle.acquisition.capture;
    for (size_t v = 0; v < c.views.size(); ++v) {
      const cv::Mat& image = c.views[v].image;
      if (image.empty()) continue;
      cv::Mat picture;
      if (image.channels() == 1)
        cv::cvtColor(image, picture, cv::COLOR_GRAY2BGR);
      else
        picture = image.clone();
      picture *= 0.6;
      for (size_t k = 0; k < at.scene.objects.size(); ++k) {
        const SceneObject& so = at.scene.objects[k];
        const cv::Mat mask = reproject_mesh(so.mesh, c.camera, c.views[v].camera_from_world);
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
        const cv::Scalar colour = palette[k % std::size(palette)];
        cv::drawContours(picture, contours, -1, colour, so.status == ObjectStatus::Confirmed ? 2 : 1);
        const cv::Moments m = cv::moments(mask, true);
        if (m.m00 > 0)
          cv::putText(picture, std::to_string(k), cv::Point(int(m.m10 / m.m00), int(m.m01 / m.m00)),
                      cv::FONT_HERSHEY_SIMPLEX, 0.6, colour, 2);
      }
      char name[32];
      std::snprintf(name, sizeof name, "%02zu-%02zu.png", a + 1, v);
      io::write_png_file(folder.path() / name, picture);
    }
  }
  io::write_text_atomically((folder.path() / "pictures.txt").string(),
                            "beamgrasp run --objects --debug: AA-VV.png, attempt AA, view VV (the last view of each "
                            "attempt is the overview): each object the scene model was separated into, outlined in "
                            "its colour and numbered as run.json's attempts[].modelled lists them; thick: confirmed "
                            "by the laser, thin: ambiguous or phantom.\n");
  folder.commit();
}

}  // namespace beamgrasp::app
