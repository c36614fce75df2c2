// Public multi-view sets into captures (shared/spec/capture-format.md): a Middlebury folder
// (`*_par.txt`: K, R, t per view) or a list of 3x4 projection matrices with images (the Oxford
// "dinosaur" and EPVH layouts), with optional ready-made masks. Views left out are written, with
// their cameras, under truth/ (truth/held_out.json), which modelling never reads, so that a
// leave-one-out or held-out evaluation can use them.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/capture.hpp"

namespace beamgrasp::io {

// One source view: x_camera = R X + t, in the source's units.
struct SourceView {
  std::string name;                 // the image's file name, e.g. dinoSR0001.png
  std::filesystem::path image;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  std::array<double, 5> dist{};     // k1, k2, p1, p2, k3 (OpenCV's, on normalised coordinates)
  int width = 0, height = 0;        // px the source states; 0: whatever the image has
};

// A Middlebury folder (or its *_par.txt): "N" then "name k11..k33 r11..r33 t1 t2 t3" per line; the
// images beside it. Throws InputError naming the file and line.
std::vector<SourceView> read_middlebury(const std::filesystem::path& folder_or_par);
// The names listed in a Middlebury folder's *_good_silhouette_images.txt; empty when it has none.
std::vector<std::string> middlebury_good_views(const std::filesystem::path& folder_or_par);
// That list's file (empty when there is none).
std::filesystem::path middlebury_good_views_file(const std::filesystem::path& folder_or_par);

// Projection matrices: a text file of lines "image p11 p12 ... p34" (row-major), or a folder of
// one file per view, NAME.P or NAME.txt, holding 12 numbers (a leading word such as CONTOUR is
// skipped), beside an image NAME.(png|jpg|ppm|pgm|bmp|tif). Each P is decomposed into K [R | t]
// (cv::decomposeProjectionMatrix; signs fixed so that K has a positive diagonal and R is a
// rotation). `image_dir` is where the images are (default: beside the matrices).
std::vector<SourceView> read_projection_matrices(const std::filesystem::path& source,
                                                 const std::filesystem::path& image_dir = {});
// The image dir/stem.(png|jpg|jpeg|ppm|pgm|bmp|tif|tiff) that exists, or an empty path.
std::filesystem::path image_beside(const std::filesystem::path& dir, const std::string& stem);

// K [R | t] of one 3x4 P; throws InputError naming `where` when P is degenerate.
SourceView decompose_projection(const Eigen::Matrix<double, 3, 4>& P, const std::string& where);

struct ImportSettings {
  double scale = 1.0;                        // source units to mm (Middlebury: metres, 1000)
  // Sources with no unit (COLMAP, NeRF): the scale that makes the workspace's longest side
  // kAutoWorkspaceMm, the paper's 120 mm cube, so that the beam grid is the one the defaults are
  // tuned for. Where a box is given it is in source units times `scale`.
  bool auto_scale = false;
  static constexpr double kAutoWorkspaceMm = 120.0;
  // The source axis that is up: x, y, z, -x, -y or -z; or auto: the cameras' mean image-up
  // direction (photographs are taken upright), made the normal of the cameras' ring where their
  // centres lie on one (a turntable).
  std::string up = "z";
  // mm, capture frame; default: the box of the object's coarse hull from its silhouettes
  // (engine/silhouette/object_extent.hpp), or, where no view shows an object, the views' common
  // field of view
  std::optional<Workspace> box;
  double fov_fraction = 0.9;                // that common field: points at least this share of the views see
  OutsideImage outside = OutsideImage::Keep; // public sets often run out of frame
  std::filesystem::path masks;               // optional folder of masks, matched by image stem
  std::vector<std::string> leave_out;        // names or stems: written under truth/, not as views
  std::vector<std::string> only;             // when not empty: the views to take (names or stems)
  std::string only_from = "ImportSettings::only";  // where `only` came from, for messages
};

struct ImportReport {
  int views = 0, held_out = 0, masks = 0;
  int deskewed = 0;                          // views whose skewed camera was resampled to one without
  Workspace workspace;
  std::string workspace_from;                // what chose it: "given", the silhouettes, or the field of view
  double scale = 1.0;                        // the source units to mm used
  Eigen::Vector3d up_in_source = Eigen::Vector3d::UnitZ();  // the source direction made +z
  // The source's world was mirrored in its z first: as given, the scene lay behind most cameras
  // (a projection list can only be decomposed that way), so up_in_source is of the mirrored world.
  bool mirrored = false;
};

// Writes the capture atomically (temporary folder, then rename). Throws InputError naming the
// image, mask or option at fault.
ImportReport import_multiview(const std::vector<SourceView>& views, const ImportSettings& s,
                              const std::filesystem::path& out);

// The views written under truth/held_out.json (decoded, with masks when there were any); empty
// when the capture has none. For evaluation tools only.
std::vector<View> read_held_out_views(const std::filesystem::path& capture_folder, std::vector<std::string>* names = nullptr);

// The rotation taking the source's `up` axis to +z (a right-handed frame); throws InputError.
Eigen::Matrix3d up_rotation(const std::string& up);
// The up direction of `views` in the source frame, as ImportSettings::up = "auto" finds it.
Eigen::Vector3d up_from_cameras(const std::vector<SourceView>& views);

}  // namespace beamgrasp::io
