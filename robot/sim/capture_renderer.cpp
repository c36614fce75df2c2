#include "robot/sim/capture_renderer.hpp"

#include <cmath>
#include <fstream>
#include <numbers>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/silhouette/centering.hpp"
#include "base/error.hpp"
#include "io/capture_io.hpp"
#include "io/image_file.hpp"
#include "io/output_folder.hpp"
#include "io/mesh_io.hpp"

namespace beamgrasp::sim {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

Pose default_robot_from_world() {
  // The table's world origin sits 400 mm in front of the robot base, world x pointing away from
  // it: the eight circle views (azimuth -110..100) then face the arm's side of the object, and the
  // gap in the circle lies beyond the object, where an arm of this reach cannot look back from.
  // (The bundled captures were rendered with an earlier placement, 420 mm; each records its own.)
  Eigen::Matrix3d r;
  r = Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitZ());
  return make_pose(r, Eigen::Vector3d(0, 400, 0));
}


SimCapture simulate_capture(const TriangleMesh& object, const Pose& world_from_object, const SimRigSettings& s) {
  SimCapture out;
  const TriangleMesh placed = transformed(object, world_from_object);
  const SimScene scene(placed);
  const CameraModel cam = default_camera(s.lens_distortion);
  Capture& c = out.capture;
  c.camera = cam;
  c.robot_from_world = s.robot_from_world;
  const AcquisitionPlan& plan = s.plan;
  auto report = [&](const std::string& stage, int done, int total) {
    if (s.progress) s.progress(stage, done, total);
  };
  RenderSettings render = s.render;

  // II.C: the overview image from straight above the world origin, then centre on the edges.
  View overview;
  overview.image_file = "overview.png";
  overview.camera_from_world = robot::overview_pose(plan);
  render.seed = s.render.seed * 7919u + 1u;
  overview.image = scene.render_gray(cam, overview.camera_from_world, render);
  report("overview", 1, 1);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double x_lo = -plan.workspace_size / 2, x_hi = plan.workspace_size / 2;
  if (s.centre_on_object) {
    if (auto est = find_object_centre(overview.image, cam, overview.camera_from_world)) {
      centre = est->centre;
      x_lo = est->min_xy.x() - plan.laser_margin;
      x_hi = est->max_xy.x() + plan.laser_margin;
    }
  }
  c.overview = overview;
  c.workspace = robot::workspace_around(plan, centre);
  x_lo = std::max(x_lo, c.workspace.min.x());
  x_hi = std::min(x_hi, c.workspace.max.x());

  // II.D: straight down at the view range, then around the circle.
  const std::vector<Pose> poses = robot::view_poses(plan, centre);
  for (size_t i = 0; i < poses.size(); ++i) {
    View v;
    v.camera_from_world = poses[i];
    render.seed = s.render.seed * 7919u + 2u + unsigned(i);
    v.image = scene.render_gray(cam, v.camera_from_world, render);
    out.true_masks.push_back(scene.render_mask(cam, v.camera_from_world));
    if (s.pad_look) v.image = dress_pad(v.image, out.true_masks.back(), *s.pad_look, render.seed);
    c.views.push_back(std::move(v));
    report("views", int(i + 1), int(poses.size()));
  }

  // II.F: the laser sweep along world X. The light plane is fixed in the camera frame.
  Laser laser;
  const Pose ref = laser_scan_pose(plan, 0.0, centre.y());
  const Eigen::Vector3d origin_w(0.0, centre.y(), plan.scan_height);
  const Eigen::Vector3d origin_c = transform_point(ref, origin_w);
  const Eigen::Vector3d n_c = rotate_vector(ref, Eigen::Vector3d::UnitX());
  laser.plane_in_camera << n_c, -n_c.dot(origin_c);
  laser.origin_in_camera = origin_c;
  LaserSettings ls{laser.plane_in_camera, origin_c};
  const int frames = std::max(1, int(std::floor((x_hi - x_lo) / plan.laser_spacing)) + 1);
  RenderSettings laser_render = s.render;
  laser_render.noise_sigma = s.laser_noise_sigma;
  for (int i = 0; i < frames; ++i) {
    View f;
    f.camera_from_world = laser_scan_pose(plan, x_lo + i * plan.laser_spacing, centre.y());
    f.image = scene.render_laser(cam, f.camera_from_world, ls, laser_render);
    laser.frames.push_back(std::move(f));
    report("laser", i + 1, frames);
  }
  c.laser = std::move(laser);

  c.truth = Truth{"truth/object.ply", world_from_object};
  out.object_mesh = object;
  return out;
}

void write_sim_capture(const SimCapture& sim, const std::filesystem::path& folder, const std::string& next_views_json) {
  io::write_capture(sim.capture, folder, [&](const std::filesystem::path& tmp) {
    io::write_ply(tmp / "truth" / "object.ply", sim.object_mesh);
    for (size_t k = 0; k < sim.object_meshes.size(); ++k) io::write_ply(tmp / sim.capture.truth->objects.at(k).mesh_file, sim.object_meshes[k]);
    if (!next_views_json.empty()) {
      io::write_file_atomically(tmp / "truth" / "next_views.json", next_views_json);
    }
    for (size_t i = 0; i < sim.true_masks.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%02zu.png", i);
      io::write_png_file(tmp / "truth" / "masks" / name, sim.true_masks[i]);
    }
  });
}

}  // namespace beamgrasp::sim
