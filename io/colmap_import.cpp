#include "io/colmap_import.hpp"

#include <map>
#include <sstream>

#include <Eigen/Geometry>

#include "base/error.hpp"
#include "io/capture_io.hpp"
#include "io/input_file.hpp"
#include "io/limits.hpp"

namespace beamgrasp::io {

namespace fs = std::filesystem;

namespace {

struct ColmapCamera {
  int width = 0, height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::array<double, 5> dist{};
};

// The lines of a COLMAP text file that are not comments or blank, with their numbers.
std::vector<std::pair<int, std::string>> content_lines(const fs::path& file) {
  std::istringstream in(read_regular_file(file, "COLMAP text file", limits::kMaxJsonFileBytes));
  std::vector<std::pair<int, std::string>> out;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    out.emplace_back(n, line);
  }
  return out;
}

// The parameter count of each model and how its parameters fill K and the distortion.
ColmapCamera camera_from(const std::string& model, const std::vector<double>& p, const std::string& where) {
  static const std::map<std::string, size_t> counts{
      {"SIMPLE_PINHOLE", 3}, {"PINHOLE", 4}, {"SIMPLE_RADIAL", 4}, {"RADIAL", 5}, {"OPENCV", 8}};
  const auto it = counts.find(model);
  if (it == counts.end())
    throw InputError(where, "camera model " + model +
                                " is not supported (SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL or OPENCV; "
                                "undistort the images with COLMAP's image_undistorter for others)");
  if (p.size() != it->second)
    throw InputError(where, model + " takes " + std::to_string(it->second) + " parameters, the line has " +
                                std::to_string(p.size()));
  ColmapCamera c;
  const bool one_focal = model == "SIMPLE_PINHOLE" || model == "SIMPLE_RADIAL" || model == "RADIAL";
  const double fx = p[0], fy = one_focal ? p[0] : p[1];
  const double cx = one_focal ? p[1] : p[2], cy = one_focal ? p[2] : p[3];
  // COLMAP's top-left pixel centre is (0.5, 0.5); the capture format's is (0, 0).
  c.K << fx, 0, cx - 0.5, 0, fy, cy - 0.5, 0, 0, 1;
  if (model == "SIMPLE_RADIAL") c.dist[0] = p[3];
  if (model == "RADIAL") c.dist = {p[3], p[4], 0, 0, 0};
  if (model == "OPENCV") c.dist = {p[4], p[5], p[6], p[7], 0};
  for (double d : c.dist)
    if (!std::isfinite(d)) throw InputError(where, "a distortion parameter is not finite");
  check_pinhole_matrix(c.K, where);
  return c;
}

std::map<int, ColmapCamera> read_cameras(const fs::path& file) {
  std::map<int, ColmapCamera> out;
  for (const auto& [n, line] : content_lines(file)) {
    const std::string where = file.string() + " line " + std::to_string(n);
    std::istringstream ls(line);
    int id = 0;
    std::string model;
    ColmapCamera size;
    if (!(ls >> id >> model >> size.width >> size.height))
      throw InputError(where, "expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]");
    if (size.width <= 0 || size.height <= 0 || size.width > limits::kMaxImageSide || size.height > limits::kMaxImageSide)
      throw InputError(where, "WIDTH and HEIGHT must be positive pixel counts up to " +
                                  std::to_string(limits::kMaxImageSide));
    std::vector<double> params;
    std::string word;
    while (ls >> word) {
      char* end = nullptr;
      const double x = std::strtod(word.c_str(), &end);
      if (!end || *end != '\0' || !std::isfinite(x)) throw InputError(where, "PARAMS: not a number: " + word);
      params.push_back(x);
    }
    ColmapCamera c = camera_from(model, params, where);
    c.width = size.width;
    c.height = size.height;
    if (!out.emplace(id, c).second) throw InputError(where, "CAMERA_ID " + std::to_string(id) + " appears twice");
  }
  if (out.empty()) throw InputError(file.string(), "no cameras");
  return out;
}

// Where the images of a COLMAP project usually are: beside the model (sparse/0 of project/,
// whose images are in project/images), else the model folder itself.
fs::path find_image_folder(const fs::path& model, const std::string& first_image) {
  for (const fs::path& dir : {model / "images", model / ".." / "images", model / ".." / ".." / "images", model})
    if (fs::exists(dir / first_image)) return dir.lexically_normal();
  return model;
}

fs::path model_file(const fs::path& model, const char* name) {
  const fs::path dir = fs::is_directory(model) ? model : model.parent_path();
  const fs::path f = dir / name;
  if (!fs::exists(f)) throw InputError(f.string(), "missing: a COLMAP text model has cameras.txt and images.txt");
  return f;
}

}  // namespace

std::vector<SourceView> read_colmap(const fs::path& model, const fs::path& image_dir_in) {
  if (!fs::exists(model)) throw InputError(model.string(), "no such folder or file");
  const fs::path cameras_file = model_file(model, "cameras.txt"), images_file = model_file(model, "images.txt");
  const std::map<int, ColmapCamera> cameras = read_cameras(cameras_file);
  // images.txt: two lines per image, the pose line and its 2-D points (which may be blank, and
  // blank lines are dropped with the comments), so the pose lines are those whose 10th field is
  // a name rather than a number.
  std::vector<SourceView> out;
  const fs::path base = fs::is_directory(model) ? model : model.parent_path();
  fs::path image_dir = image_dir_in;
  for (const auto& [n, line] : content_lines(images_file)) {
    const std::string where = images_file.string() + " line " + std::to_string(n);
    std::istringstream ls(line);
    std::vector<std::string> f;
    for (std::string w; ls >> w;) f.push_back(w);
    // A POINTS2D line is triples of numbers; a pose line has exactly 10 fields, the last a name.
    if (f.size() != 10) {
      if (f.size() % 3 == 0) continue;
      throw InputError(where, "expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME (" + std::to_string(f.size()) +
                                  " fields)");
    }
    double q[4], t[3];
    const char* field[7] = {"QW", "QX", "QY", "QZ", "TX", "TY", "TZ"};
    for (int k = 0; k < 7; ++k) {
      char* end = nullptr;
      const double x = std::strtod(f[size_t(k + 1)].c_str(), &end);
      if (!end || *end != '\0' || !std::isfinite(x)) throw InputError(where, std::string(field[k]) + ": not a number: " + f[size_t(k + 1)]);
      (k < 4 ? q[k] : t[k - 4]) = x;
    }
    const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
    if (std::abs(quat.norm() - 1.0) > 1e-3)
      throw InputError(where, "QW QX QY QZ is not a unit quaternion (norm " + std::to_string(quat.norm()) + ")");
    char* end = nullptr;
    const long cam_id = std::strtol(f[8].c_str(), &end, 10);
    if (!end || *end != '\0') throw InputError(where, "CAMERA_ID: not an integer: " + f[8]);
    const auto cam = cameras.find(int(cam_id));
    if (cam == cameras.end())
      throw InputError(where, "CAMERA_ID " + f[8] + " is not in " + cameras_file.string());
    SourceView v;
    v.name = f[9];
    v.R = quat.normalized().toRotationMatrix();
    v.t = Eigen::Vector3d(t[0], t[1], t[2]);
    v.K = cam->second.K;
    v.dist = cam->second.dist;
    v.width = cam->second.width;
    v.height = cam->second.height;
    if (image_dir.empty()) image_dir = find_image_folder(base, v.name);
    v.image = image_dir / v.name;
    if (!fs::exists(v.image)) throw InputError(where, "no image " + v.image.string() + " (give the folder with --images)");
    out.push_back(v);
  }
  if (out.empty()) throw InputError(images_file.string(), "no images");
  return out;
}

}  // namespace beamgrasp::io
