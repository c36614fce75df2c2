// A NeRF `transforms.json` (instant-ngp, nerfstudio) into source views for import_multiview
// (io/multiview_import.hpp).
//
// Intrinsics: fl_x / fl_y / cx / cy in pixels, or camera_angle_x (and camera_angle_y) as the full
// field of view in radians; cx, cy default to the image centre; optional k1 k2 p1 p2 (OpenCV's
// terms); any of them (and w, h) may be given per frame instead. Like COLMAP, nerfstudio puts the
// top-left pixel's centre at (0.5, 0.5) where the capture format puts it at (0, 0), so the
// principal point moves by half a pixel. Each frame's transform_matrix is camera-to-world in the
// OpenGL convention (the camera looks down -z with y up); the capture's camera looks down +z with y
// down. `file_path` is relative to the file's folder, with or without the image's extension.
// NeRF files carry no unit: import_multiview's auto scale (ImportSettings::auto_scale) sizes them.
#pragma once

#include <filesystem>
#include <vector>

#include "io/multiview_import.hpp"

namespace beamgrasp::io {

// `source`: the transforms.json, or the folder holding one. Throws InputError naming the file and
// the key (frames[3].transform_matrix) at fault.
std::vector<SourceView> read_nerf(const std::filesystem::path& source);

}  // namespace beamgrasp::io
