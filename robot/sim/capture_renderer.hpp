// The simulated rig: the paper's acquisition plan (II.C centering, II.D nine views, II.F laser
// sweep) rendered with Embree into a capture, with ground truth under truth/.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/capture.hpp"
#include "engine/core/mesh.hpp"
#include "robot/acquisition_plan.hpp"
#include "robot/sim/pad_look.hpp"
#include "robot/sim/renderer.hpp"

namespace beamgrasp::sim {

using robot::AcquisitionPlan;
using robot::laser_scan_pose;


struct SimRigSettings {
  AcquisitionPlan plan;
  bool lens_distortion = true;
  RenderSettings render;            // noise and seed of the silhouette views
  double laser_noise_sigma = 0.0;   // grey levels in the laser frames (none keeps PNGs small)
  bool centre_on_object = true;     // aim the views with the II.C centering step
  Pose robot_from_world = Pose::Identity();
  // The nine views' pad dressed as a real photograph's cloth (robot/sim/pad_look.hpp); the
  // overview and the laser frames keep the black pad.
  std::optional<PadLook> pad_look;
  std::function<void(const std::string& stage, int done, int total)> progress;
};

// The rig's fixed calibration: where the table sits in the robot's base frame.
Pose default_robot_from_world();

struct SimCapture {
  Capture capture;                  // images decoded in memory
  TriangleMesh object_mesh;         // truth, object coordinates
  std::vector<cv::Mat> true_masks;  // truth, one per view
  // Several objects on the table: each one's mesh (object coordinates), in capture.truth.objects' order.
  std::vector<TriangleMesh> object_meshes;
};

SimCapture simulate_capture(const TriangleMesh& object, const Pose& world_from_object,
                            const SimRigSettings& settings);

// Writes the capture (atomically) with truth/object.ply, truth/objects/NN.ply (several objects) and truth/masks/NN.png, and, when given,
// truth/next_views.json (what --views auto chose: for evaluation, never read by the engine).
void write_sim_capture(const SimCapture& sim, const std::filesystem::path& folder,
                       const std::string& next_views_json = {});


}  // namespace beamgrasp::sim
