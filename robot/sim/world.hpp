// The simulated workcell as built: the rig's true geometry (what calibration must recover), the
// scene on the table, the errors a real arm adds, and the physics of closing the jaws on the object.
#pragma once

#include <optional>
#include <random>

#include "engine/grasp/grasp.hpp"
#include "engine/core/mesh.hpp"
#include "robot/arm/kinematics.hpp"
#include "robot/rig_calibration.hpp"
#include "robot/sim/renderer.hpp"

namespace beamgrasp::sim {

// A small rigid motion: translation N(0, mm) per axis, rotation N(0, deg) about each axis.
Pose random_pose_error(std::mt19937& rng, double mm, double deg);

struct RigAsBuilt {
  CameraModel camera;
  Pose robot_from_world = Pose::Identity();
  Pose flange_from_camera = Pose::Identity(), flange_from_laser = Pose::Identity(), flange_from_tool = Pose::Identity();
  Eigen::Vector4d laser_plane_in_camera{0, 0, 1, 0};
  Eigen::Vector3d laser_origin_in_camera = Eigen::Vector3d::Zero();
  // The true values as a calibration (what a perfect calibration would write).
  robot::Calibration as_calibration() const;
};

// The URDF's camera, laser and tool frames on the flange, the default camera and table placement.
// A non-zero build_seed builds the rig as a workshop would: the camera and laser mounted a little
// off their drawings (about 2 mm, 1 degree) and the table placed a little off (3 mm, 0.5
// degree), so calibration has something to find.
RigAsBuilt rig_as_built(const robot::ArmKinematics& arm, bool lens_distortion = true, unsigned build_seed = 0);

// What a real arm and rig get wrong, seeded. Pose error: each move ends this far (1 sigma, per
// axis) from where the controller reports; hand-eye error: the calibration's camera-to-wrist is
// off by this much; laser timing: frames are exposed this long after their time stamp.
struct SimErrors {
  double pose_mm = 0, pose_deg = 0;
  double hand_eye_mm = 0, hand_eye_deg = 0;
  double laser_timing_ms = 0;
  unsigned seed = 1;
  bool any() const { return pose_mm > 0 || pose_deg > 0 || hand_eye_mm > 0 || hand_eye_deg > 0 || laser_timing_ms != 0; }
};


// Where the jaws stop when a centred parallel gripper at world_from_tool closes from `opening`
// towards `target_width` on the object.
struct JawClosing {
  double width = 0;          // mm between the jaws when they stopped
  bool touched[2] = {false, false};
  double object_shift = 0;   // mm the first jaw pushed the object along the closing axis
};

class SimWorld {
 public:
  SimWorld(RigAsBuilt rig, TriangleMesh object, const Pose& world_from_object, std::optional<Checkerboard> board = {});

  const SimScene& scene() const { return scene_; }
  const RigAsBuilt& rig() const { return rig_; }
  const TriangleMesh& object_in_world() const { return object_in_world_; }
  const TriangleMesh& object() const { return object_; }
  const Pose& world_from_object() const { return world_from_object_; }
  bool has_object() const { return !object_.triangles.empty(); }

  JawClosing close_jaws(const Pose& world_from_tool, const Gripper& gripper, double opening, double target_width) const;

 private:
  RigAsBuilt rig_;
  TriangleMesh object_, object_in_world_;
  Pose world_from_object_;
  SimScene scene_;
};

}  // namespace beamgrasp::sim
