// A capture in memory: what one modelling-and-grasping run sees (shared/spec/capture-format.md).
// Plain data; io/capture_io reads and writes it, the engine never touches files through it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/core/camera.hpp"
#include "engine/core/pose.hpp"

namespace beamgrasp {

enum class OutsideImage { Carve, Keep };

struct Workspace {
  Eigen::Vector3d min{-60, -60, 0};  // mm, world
  Eigen::Vector3d max{60, 60, 120};  // mm, world
};

// One image taken from one camera pose.
struct View {
  std::string image_file;            // relative to the capture folder
  Pose camera_from_world = Pose::Identity();
  std::optional<CameraModel> camera; // overrides the capture's camera when present
  std::string mask_file;             // optional ready-made silhouette; empty when none
  cv::Mat image;                     // 8-bit gray or BGR, decoded
  cv::Mat mask;                      // 8-bit, 255 object, 0 background; empty when none
};

struct Laser {
  Eigen::Vector4d plane_in_camera{0, 0, 1, 0};  // nx, ny, nz, d with |n| = 1
  std::optional<Eigen::Vector3d> origin_in_camera;  // mm, where the light fans out from
  std::vector<View> frames;          // laser frames (8-bit BGR), no masks
};

struct Truth {
  std::string mesh_file;             // relative, e.g. truth/object.ply (object coordinates)
  Pose world_from_object = Pose::Identity();
  // Several objects on the table: mesh_file is their union, and each object is here too
  // (truth/objects/NN.ply, object coordinates, at its own pose).
  struct Object {
    std::string name, mesh_file;
    Pose world_from_object = Pose::Identity();
  };
  std::vector<Object> objects;
};

struct Capture {
  CameraModel camera;
  Workspace workspace;
  OutsideImage outside_image = OutsideImage::Carve;
  std::optional<Pose> robot_from_world;
  std::optional<View> overview;
  std::vector<View> views;
  std::optional<Laser> laser;
  std::optional<Truth> truth;        // evaluation tools only: modelling and planning never read it

  const CameraModel& camera_of(const View& v) const { return v.camera ? *v.camera : camera; }
};

// Where each silhouette view's camera was (world mm), in view order.
inline std::vector<Eigen::Vector3d> view_centres(const Capture& c) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(c.views.size());
  for (const View& v : c.views) out.push_back(camera_centre(v.camera_from_world));
  return out;
}

}  // namespace beamgrasp
