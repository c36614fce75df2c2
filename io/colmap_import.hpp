// A COLMAP text model (cameras.txt, images.txt) into source views for import_multiview
// (io/multiview_import.hpp): https://colmap.github.io/format.html.
//
// COLMAP stores world-to-camera as a unit quaternion QW QX QY QZ and a translation (x_cam = R X + t,
// the camera looking down +z, y down, as the capture format); its pixel coordinates put the top-left
// pixel's centre at (0.5, 0.5), the capture format's at (0, 0), so the principal point moves by
// half a pixel. Camera models SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL and OPENCV; their
// radial and tangential terms are OpenCV's k1, k2, p1, p2 on normalised coordinates, carried into
// the capture's camera as they are.
#pragma once

#include <filesystem>
#include <vector>

#include "io/multiview_import.hpp"

namespace beamgrasp::io {

// `model`: the folder with cameras.txt and images.txt (or either file). `image_dir`: where the
// images are (default: the first of model/images, model/../images, model/../../images, model that
// holds the first image). Throws InputError naming the file, line and field.
std::vector<SourceView> read_colmap(const std::filesystem::path& model, const std::filesystem::path& image_dir = {});

}  // namespace beamgrasp::io
