#include "robot/rig_calibration.hpp"

#include <fstream>
#include <sstream>

#include "base/error.hpp"
#include "engine/core/printable_text.hpp"
#include "io/capture_io.hpp"
#include "io/json_fields.hpp"
#include "io/limits.hpp"

namespace beamgrasp::robot {

using io::json;

Calibration read_calibration(const std::filesystem::path& file) {
  return calibration_from_json(io::read_json_file(file.string(), "the calibration file"), file);
}

Calibration calibration_from_json(const json& j, const std::filesystem::path& file) {
  try {
    if (io::text(io::require(j, "format", ""), "format") != "calibration/1")
      throw InputError("format", "expected \"calibration/1\"");
    Calibration c;
    c.camera = io::read_camera(io::require(j, "camera", ""), "camera");
    c.robot_from_world = io::rigid_pose(io::require(j, "robot_from_world", ""), "robot_from_world");
    c.flange_from_camera = io::rigid_pose(io::require(j, "flange_from_camera", ""), "flange_from_camera");
    c.flange_from_tool = io::rigid_pose(io::require(j, "flange_from_tool", ""), "flange_from_tool");
    const json& laser = io::require(j, "laser", "");
    const auto pl = io::numbers(io::require(laser, "plane_in_camera", "laser"), "laser.plane_in_camera", 4);
    c.laser_plane_in_camera = Eigen::Vector4d(pl[0], pl[1], pl[2], pl[3]);
    if (std::abs(c.laser_plane_in_camera.head<3>().norm() - 1.0) > 1e-6)
      throw InputError("laser.plane_in_camera", "normal (nx, ny, nz) must be a unit vector");
    // The same check as a capture's laser (io/capture_io.cpp): a plane through the camera centre
    // triangulates nothing, found here at load and not after the acquisition.
    if (std::abs(pl[3]) < 1.0)
      throw InputError("laser.plane_in_camera", "the light plane passes within 1 mm of the camera centre (d = " +
                                                    number_text(pl[3]) + "), so no depth can be triangulated");
    if (std::abs(pl[3]) > io::limits::kMaxCoordinateMm)
      throw InputError("laser.plane_in_camera", "the light plane lies " + number_text(std::abs(pl[3])) +
                                                    " mm from the camera, over the limit of " +
                                                    number_text(io::limits::kMaxCoordinateMm) + " mm");
    const auto o = io::numbers(io::require(laser, "origin_in_camera", "laser"), "laser.origin_in_camera", 3);
    c.laser_origin_in_camera = Eigen::Vector3d(o[0], o[1], o[2]);
    if (c.laser_origin_in_camera.cwiseAbs().maxCoeff() > 1e4)
      throw InputError("laser.origin_in_camera", "lies more than 10 m from the camera");
    if (j.contains("fit")) {
      const json& fit = j["fit"];
      if (fit.contains("reprojection_px")) c.reprojection_px = io::number(fit["reprojection_px"], "fit.reprojection_px");
      if (fit.contains("laser_plane_rms_mm"))
        c.laser_plane_rms_mm = io::number(fit["laser_plane_rms_mm"], "fit.laser_plane_rms_mm");
      if (fit.contains("table_plane_rms_mm")) {
        c.table_plane_rms_mm = io::number(fit["table_plane_rms_mm"], "fit.table_plane_rms_mm");
        if (!(c.table_plane_rms_mm >= 0 && c.table_plane_rms_mm <= 50))
          throw InputError("fit.table_plane_rms_mm", "must lie in [0, 50] mm, not " + number_text(c.table_plane_rms_mm));
      }
      if (fit.contains("images")) c.images = io::integer(fit["images"], "fit.images");
    }
    return c;
  } catch (const InputError& e) {
    throw InputError(file.string() + ": " + e.where(), e.detail());
  }
}

void write_calibration(const std::filesystem::path& file, const Calibration& c) {
  json j;
  j["format"] = "calibration/1";
  j["camera"] = io::camera_json(c.camera);
  j["robot_from_world"] = io::pose_json(c.robot_from_world);
  j["flange_from_camera"] = io::pose_json(c.flange_from_camera);
  j["flange_from_tool"] = io::pose_json(c.flange_from_tool);
  j["laser"] = {{"plane_in_camera", io::vector_json(c.laser_plane_in_camera)},
                {"origin_in_camera", io::vector_json(c.laser_origin_in_camera)}};
  j["fit"] = {{"reprojection_px", c.reprojection_px}, {"laser_plane_rms_mm", c.laser_plane_rms_mm},
              {"table_plane_rms_mm", c.table_plane_rms_mm}, {"images", c.images}};
  if (!file.parent_path().empty()) std::filesystem::create_directories(file.parent_path());
  io::write_text_atomically(file.string(), j.dump(2) + "\n");
}

Pose BoardSpec::world_from_board() const {
  Pose p = Pose::Identity();
  p(1, 1) = -1;
  p(2, 2) = -1;
  p(0, 3) = first_corner.x();
  p(1, 3) = first_corner.y();
  return p;
}

}  // namespace beamgrasp::robot
