// How far the model's surface sits from the silhouettes, per view (a diagnostic: it prints tables
// and asserts nothing; the tests that assert the figures are Model.SurfaceSits* and
// Silhouette.Boundary*). Each row is one capture (seed 1, rendered): the signed mean boundary
// offset (px) of the reprojected mesh in each view. Run with
//   build/bench/beamgrasp_surface_offsets [objects|box|wedge]
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/core/reprojection.hpp"
#include "engine/model/model_mesh.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "robot/sim/capture_renderer.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/object_set.hpp"

using namespace beamgrasp;

namespace {

void print_offsets(const std::string& name, const Capture& c, const TriangleMesh& mesh, const std::vector<cv::Mat>& masks) {
  double sum = 0, worst = 0;
  std::printf("%-34s", name.c_str());
  for (size_t i = 0; i < c.views.size(); ++i) {
    const View& v = c.views[i];
    const double o = boundary_offset_px(reproject_mesh(mesh, c.camera_of(v), v.camera_from_world), masks[i]);
    sum += o;
    if (std::abs(o) > std::abs(worst)) worst = o;
    std::printf(" %+.2f", o);
  }
  std::printf(" | mean %+.2f worst %+.2f\n", sum / double(c.views.size()), worst);
}

sim::SimCapture render(const char* object, sim::PoseKind pose) {
  const sim::SimObject obj = sim::sim_object(object);
  sim::SimRigSettings rig;
  rig.render.seed = 1;
  return sim::simulate_capture(obj.mesh, sim::object_pose(obj.mesh, pose, 1), rig);
}

// The silhouette-only mesh against the masks it was carved from, interval ends alone and with the
// silhouette vertices; then the combined mesh against the true masks.
void rendered_objects() {
  for (const char* o : {"box", "cylinder", "t-profile", "wedge", "star", "plate", "hexnut", "bracket"})
    for (sim::PoseKind pose : {sim::PoseKind::Flat, sim::PoseKind::Tilted}) {
      const sim::SimCapture cap = render(o, pose);
      const ModelResult r = build_model(cap.capture, {});
      const std::vector<Silhouette> from = extract_silhouettes(cap.capture, {});
      std::vector<cv::Mat> masks;
      for (const Silhouette& s : from) masks.push_back(s.mask);
      const std::string n = std::string(o) + (pose == sim::PoseKind::Flat ? "/flat" : "/tilted");
      print_offsets(n + " ends", cap.capture, extract_model_mesh(r.beams, r.silhouette_only), masks);
      print_offsets(n + " silhouettes", cap.capture,
                    extract_model_mesh(r.beams, r.silhouette_only, kernel_views(cap.capture, from)), masks);
      print_offsets(n + " combined vs truth", cap.capture, r.mesh, cap.true_masks);
    }
}

// A 40 x 30 x 20 box given its exact masks as ready-made masks, yawed 0 to 45 degrees.
void box_with_exact_masks() {
  for (double yaw : {0.0, 10.0, 30.0, 45.0}) {
    Pose w = Pose::Identity();
    w.topLeftCorner<3, 3>() = Eigen::AngleAxisd(yaw * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    w(0, 3) = 0.37;
    w(1, 3) = -0.61;
    sim::SimRigSettings rig;
    rig.render.seed = 1;
    sim::SimCapture cap = sim::simulate_capture(sim::make_box(40, 30, 20), w, rig);
    for (size_t i = 0; i < cap.capture.views.size(); ++i) cap.capture.views[i].mask = cap.true_masks[i];
    const ModelResult r = build_model(cap.capture, {});
    const std::string n = "box yaw " + std::to_string(int(yaw));
    print_offsets(n + " ends", cap.capture, extract_model_mesh(r.beams, r.silhouette_only), cap.true_masks);
    print_offsets(n + " silhouettes", cap.capture,
                  extract_model_mesh(r.beams, r.silhouette_only, kernel_views(cap.capture, r.silhouettes)),
                  cap.true_masks);
  }
}

// The flat wedge's combined mesh against its true masks, with one laser proof changed at a time.
void wedge_laser_proofs() {
  const sim::SimCapture cap = render("wedge", sim::PoseKind::Flat);
  for (int variant = 0; variant < 7; ++variant) {
    Capture c = cap.capture;
    ModelSettings s;
    std::string name = "wedge default";
    if (variant == 1) s.laser_carve.max_sheet_gap = 0, name = "wedge no between-sheets";
    if (variant == 2) c.laser->origin_in_camera.reset(), name = "wedge no light path";
    if (variant == 3) s.laser_carve.band_px = 0.5, name = "wedge band 0.5";
    if (variant == 4) s.laser_carve.margin = 1.0, name = "wedge margin 1";
    if (variant == 5) s.laser_carve.depth_per_px = 3.0, name = "wedge depth/px 3";
    if (variant == 6) s.laser_carve.band_px = 0.5, s.laser_carve.margin = 1.0, name = "wedge band 0.5, margin 1";
    print_offsets(name, c, build_model(c, s).mesh, cap.true_masks);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string which = argc > 1 ? argv[1] : "all";
  if (which == "all" || which == "objects") rendered_objects();
  if (which == "all" || which == "box") box_with_exact_masks();
  if (which == "all" || which == "wedge") wedge_laser_proofs();
  return 0;
}
