#include "io/nerf_import.hpp"

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "base/error.hpp"
#include "io/capture_io.hpp"
#include "io/image_file.hpp"
#include "io/json_fields.hpp"
#include "io/limits.hpp"

namespace beamgrasp::io {

namespace fs = std::filesystem;

namespace {

// A key of the frame, else of the file, else nothing.
const json* intrinsic(const json& frame, const json& top, const char* key) {
  if (frame.contains(key)) return &frame[key];
  if (top.contains(key)) return &top[key];
  return nullptr;
}

// `where` names the frame ("FILE: frames[3]"), `file` the file: a key of the frame is named
// "FILE: frames[3].fl_x", one of the file "FILE: fl_x".
double number_or(const json& frame, const json& top, const char* key, double otherwise, const std::string& where,
                 const std::string& file) {
  const json* v = intrinsic(frame, top, key);
  if (!v) return otherwise;
  const double x = number(*v, frame.contains(key) ? where + "." + key : file + ": " + key);
  if (!std::isfinite(x)) throw InputError(frame.contains(key) ? where + "." + key : file + ": " + key, "is not finite");
  return x;
}

// The frame's image: file_path as given, else with an image extension added.
fs::path frame_image(const fs::path& dir, const std::string& file_path, const std::string& where) {
  const fs::path p = dir / file_path;
  if (fs::is_regular_file(p)) return p;
  const fs::path found = image_beside(p.parent_path(), p.filename().string());
  if (found.empty()) throw InputError(where, "no image " + p.string() + " (with or without an image extension)");
  return found;
}

// The image's size from its header when the file does not state w and h.
cv::Size image_size(const fs::path& image, const std::string& where) {
  return read_image_file(image, cv::IMREAD_UNCHANGED, where).size();
}

}  // namespace

std::vector<SourceView> read_nerf(const fs::path& source) {
  const fs::path file = fs::is_directory(source) ? source / "transforms.json" : source;
  const json top = read_json_file(file.string(), " (a NeRF capture has a transforms.json)");
  const std::string f = file.string();
  if (!top.is_object()) throw InputError(f, "not a JSON object");
  const json& frames = require(top, "frames", f);
  if (!frames.is_array() || frames.empty()) throw InputError(f + ": frames", "must be a non-empty array");
  if (frames.size() > size_t(limits::kMaxViews))
    throw InputError(f + ": frames", "has " + std::to_string(frames.size()) + " frames, over the limit of " +
                                         std::to_string(limits::kMaxViews));
  std::vector<SourceView> out;
  for (size_t i = 0; i < frames.size(); ++i) {
    const json& fr = frames[i];
    const std::string path = "frames[" + std::to_string(i) + "]";
    const std::string where = f + ": " + path;
    if (!fr.is_object()) throw InputError(where, "must be an object");
    SourceView v;
    const std::string file_path = text(require(fr, "file_path", where), f + ": " + path + ".file_path");
    v.image = frame_image(file.parent_path(), file_path, f + ": " + path + ".file_path");
    v.name = v.image.filename().string();
    // The image size: w and h when given, else the image's own.
    int w = 0, h = 0;
    if (intrinsic(fr, top, "w") && intrinsic(fr, top, "h")) {
      const double wd = number_or(fr, top, "w", 0, where, f), hd = number_or(fr, top, "h", 0, where, f);
      if (!(wd >= 1 && hd >= 1 && wd <= limits::kMaxImageSide && hd <= limits::kMaxImageSide))
        throw InputError(where, "w and h must be positive pixel counts up to " + std::to_string(limits::kMaxImageSide));
      w = int(std::lround(wd));
      h = int(std::lround(hd));
      v.width = w;
      v.height = h;
    } else {
      const cv::Size s = image_size(v.image, where);
      w = s.width;
      h = s.height;
    }
    // Focal lengths: fl_x (fl_y) in pixels, else from the full field of view.
    double fx = number_or(fr, top, "fl_x", 0, where, f), fy = number_or(fr, top, "fl_y", 0, where, f);
    if (!(fx > 0)) {
      const double ax = number_or(fr, top, "camera_angle_x", 0, where, f);
      if (!(ax > 0 && ax < M_PI)) throw InputError(where, "needs fl_x or camera_angle_x (radians, in (0, pi))");
      fx = 0.5 * w / std::tan(0.5 * ax);
    }
    if (!(fy > 0)) {
      const double ay = number_or(fr, top, "camera_angle_y", 0, where, f);
      fy = ay > 0 && ay < M_PI ? 0.5 * h / std::tan(0.5 * ay) : fx;
    }
    const double cx = number_or(fr, top, "cx", 0.5 * w, where, f), cy = number_or(fr, top, "cy", 0.5 * h, where, f);
    v.K << fx, 0, cx - 0.5, 0, fy, cy - 0.5, 0, 0, 1;  // nerfstudio's (0.5, 0.5) pixel centre to the capture's (0, 0)
    check_pinhole_matrix(v.K, where);
    v.dist = {number_or(fr, top, "k1", 0, where, f), number_or(fr, top, "k2", 0, where, f),
              number_or(fr, top, "p1", 0, where, f), number_or(fr, top, "p2", 0, where, f), 0.0};
    // Camera-to-world, OpenGL: flip y and z into the capture's camera, then invert.
    const json& tm = require(fr, "transform_matrix", where);
    const std::string tm_path = where + ".transform_matrix";
    if (!tm.is_array() || (tm.size() != 4 && tm.size() != 3)) throw InputError(tm_path, "must be 4 (or 3) rows of 4 numbers");
    Eigen::Matrix4d c2w = Eigen::Matrix4d::Identity();
    for (size_t r = 0; r < tm.size(); ++r) {
      const std::vector<double> row = numbers(tm[r], tm_path + "[" + std::to_string(r) + "]", 4);
      for (int c = 0; c < 4; ++c) c2w(int(r), c) = row[size_t(c)];
    }
    const Eigen::Matrix3d gl = c2w.topLeftCorner<3, 3>();
    if (!c2w.allFinite() || (gl.transpose() * gl - Eigen::Matrix3d::Identity()).norm() > 1e-3 || gl.determinant() <= 0)
      throw InputError(tm_path, "its rotation is not a rotation (R^T R must be the identity and det R = +1, to 1e-3)");
    const Eigen::Matrix3d world_from_camera = nearest_rotation(gl) * Eigen::Vector3d(1, -1, -1).asDiagonal();
    v.R = world_from_camera.transpose();
    v.t = -v.R * c2w.topRightCorner<3, 1>();
    out.push_back(v);
  }
  return out;
}

}  // namespace beamgrasp::io
