#include "io/capture_io.hpp"

#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <sstream>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include "base/error.hpp"
#include "engine/core/printable_text.hpp"
#include "io/image_file.hpp"
#include "io/input_file.hpp"
#include "io/json_fields.hpp"
#include "io/limits.hpp"
#include "io/output_folder.hpp"

namespace beamgrasp::io {

namespace fs = std::filesystem;

namespace {

constexpr double kMaxDistortionCoefficient = 1000.0;

}  // namespace

void check_pinhole_matrix(const Eigen::Matrix3d& K, const std::string& where) {
  // Focal lengths of a real lens in pixels and the last row 0 0 1: a focal length of 1e-300 makes
  // every projection NaN.
  for (const auto& [f, name] : {std::pair{K(0, 0), "fx (K[0])"}, std::pair{K(1, 1), "fy (K[4])"}})
    if (!(f >= limits::kMinFocalPx && f <= limits::kMaxFocalPx))
      throw InputError(where, std::string(name) + " = " + number_text(f) + " px: focal lengths must lie between " +
                                  number_text(limits::kMinFocalPx) + " and " + number_text(limits::kMaxFocalPx) + " px");
  if (!(std::abs(K(0, 1)) <= K(0, 0)))
    throw InputError(where, "skew K[1] = " + number_text(K(0, 1)) + " is larger than the focal length");
  if (!(std::abs(K(1, 0)) <= 1e-9 && std::abs(K(2, 0)) <= 1e-9 && std::abs(K(2, 1)) <= 1e-9 && std::abs(K(2, 2) - 1) <= 1e-9))
    throw InputError(where, "must be upper triangular with K[8] = 1 (rows fx s cx, 0 fy cy, 0 0 1)");
}

void check_intrinsics(const CameraModel& cam, const std::string& path) {
  const Eigen::Matrix3d& K = cam.K;
  const std::string where = path + ".K";
  check_pinhole_matrix(K, where);
  // The format's K has no skew slot in use (shared/spec/capture-format.md), and every projection
  // here is fx x + cx: a skewed K would be read and silently mis-projected. `import` resamples a
  // skewed source camera's images into one without skew.
  if (!(std::abs(K(0, 1)) <= 1e-9 * K(0, 0)))
    throw InputError(where, "skew K[1] = " + number_text(K(0, 1)) +
                                " must be 0 (the capture format's cameras have none; beamgrasp import resamples a "
                                "skewed camera's images)");
  // The principal point near the image: a centre at 1e300 makes every projection NaN too.
  const double reach = limits::kMaxPrincipalPointOffset;
  if (!(std::abs(K(0, 2) - cam.width / 2.0) <= reach * cam.width) ||
      !(std::abs(K(1, 2) - cam.height / 2.0) <= reach * cam.height))
    throw InputError(where, "principal point (" + number_text(K(0, 2)) + ", " + number_text(K(1, 2)) +
                                ") lies more than " + std::to_string(int(reach)) + " image sizes from the image centre");
}

CameraModel read_camera(const json& j, const std::string& path) {
  CameraModel cam;
  cam.width = integer(require(j, "width", path), path + ".width");
  cam.height = integer(require(j, "height", path), path + ".height");
  if (cam.width <= 0 || cam.height <= 0) throw InputError(path, "width and height must be positive");
  if (cam.width > limits::kMaxImageSide || cam.height > limits::kMaxImageSide ||
      std::int64_t(cam.width) * cam.height > limits::kMaxImagePixels)
    throw InputError(path, "camera of " + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                               " is over the limit of " + std::to_string(limits::kMaxImageSide) + " px a side and " +
                               std::to_string(limits::kMaxImagePixels) + " pixels");
  const auto k = numbers(require(j, "K", path), path + ".K", 9);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) cam.K(r, c) = k[3 * r + c];
  check_intrinsics(cam, path);
  if (j.contains("dist")) {
    const auto d = numbers(j["dist"], path + ".dist", 5);
    for (int i = 0; i < 5; ++i) {
      // Beyond this no lens is described, and the undistortion's polynomial overflows.
      if (std::abs(d[i]) > kMaxDistortionCoefficient)
        throw InputError(path + ".dist[" + std::to_string(i) + "]",
                         "coefficient " + number_text(d[i]) + " is beyond +-" + std::to_string(int(kMaxDistortionCoefficient)));
      cam.dist[i] = d[i];
    }
  }
  return cam;
}

json camera_json(const CameraModel& cam) {
  json j;
  j["width"] = cam.width;
  j["height"] = cam.height;
  json k = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) k.push_back(cam.K(r, c));
  j["K"] = k;
  if (cam.has_distortion()) j["dist"] = std::vector<double>(cam.dist.begin(), cam.dist.end());
  return j;
}


namespace {

// True when `p` names something inside `folder` once every symlink is followed.
bool stays_inside(const fs::path& folder, const fs::path& p, std::error_code& ec) {
  const fs::path root = fs::weakly_canonical(folder, ec);
  if (ec) return false;
  const fs::path real = fs::weakly_canonical(p, ec);
  if (ec) return false;
  auto r = root.begin();
  auto q = real.begin();
  for (; r != root.end(); ++r, ++q)
    if (q == real.end() || *q != *r) return false;
  return true;
}

// Resolves a relative path inside the capture folder; rejects absolute paths, '..' escapes and
// symlinks that lead out of the folder (the spec forbids paths that leave it).
}  // namespace

fs::path resolve_in_capture(const fs::path& folder, const std::string& rel, const std::string& key) {
  if (rel.empty()) throw InputError(key, "empty path");
  if (rel.find('\0') != std::string::npos) throw InputError(key, "path contains a NUL character");
  if (rel.size() > limits::kMaxPathBytes)
    throw InputError(key, "path is " + std::to_string(rel.size()) + " bytes, longer than the file system allows (" +
                              std::to_string(limits::kMaxPathBytes) + ")");
  for (const auto& part : fs::path(rel))
    if (part.string().size() > limits::kMaxNameBytes)
      throw InputError(key, "a name in path '" + rel + "' is " + std::to_string(part.string().size()) +
                                " bytes, longer than the file system allows (" + std::to_string(limits::kMaxNameBytes) + ")");
  const fs::path p(rel);
  if (p.is_absolute()) throw InputError(key, "absolute path '" + rel + "' is not allowed");
  const fs::path norm = p.lexically_normal();
  if (norm.empty() || *norm.begin() == "..")
    throw InputError(key, "path '" + rel + "' leaves the capture folder");
  const fs::path full = folder / norm;
  std::error_code ec;
  if (!stays_inside(folder, full, ec)) {
    if (ec) throw InputError(key, "path '" + rel + "' cannot be resolved: " + ec.message());
    throw InputError(key, "path '" + rel + "' leads out of the capture folder through a symbolic link");
  }
  return full;
}

namespace {

// The pixels a capture's images decode to, from capture.json alone (every image has its camera's
// size), against the limits that add up: the views, their masks and the overview are held in memory
// together; the laser frames are decoded one at a time, so only their time adds up.
void check_capture_pixels(const json& j, const CameraModel& capture_camera) {
  const auto pixels_of = [&](const json& view, const std::string& path) {
    const CameraModel cam =
        view.is_object() && view.contains("camera") ? read_camera(view["camera"], path + ".camera") : capture_camera;
    return std::int64_t(cam.width) * cam.height;
  };
  std::int64_t held = 0, laser = 0;
  if (j.contains("overview")) held += pixels_of(j["overview"], "overview");
  const json& views = j["views"];
  for (size_t i = 0; i < views.size(); ++i) {
    const bool mask = views[i].is_object() && views[i].contains("mask");
    held += pixels_of(views[i], "views[" + std::to_string(i) + "]") * (mask ? 2 : 1);
  }
  if (j.contains("laser") && j["laser"].is_object() && j["laser"].contains("frames") && j["laser"]["frames"].is_array()) {
    const json& frames = j["laser"]["frames"];
    if (frames.size() <= size_t(limits::kMaxLaserFrames))
      for (size_t i = 0; i < frames.size(); ++i) laser += pixels_of(frames[i], "laser.frames[" + std::to_string(i) + "]");
  }
  const auto mpx = [](std::int64_t p) { return std::to_string(p / 1'000'000) + " Mpx"; };
  if (held > limits::kMaxCaptureViewPixels)
    throw InputError("views", "the views, masks and overview decode to " + mpx(held) + ", over the limit of " +
                                  mpx(limits::kMaxCaptureViewPixels) + " a capture (scale the images down)");
  if (laser > limits::kMaxCaptureLaserPixels)
    throw InputError("laser.frames", "the laser frames decode to " + mpx(laser) + ", over the limit of " +
                                         mpx(limits::kMaxCaptureLaserPixels) + " a capture");
}

cv::Mat read_image(const fs::path& folder, const std::string& rel, const std::string& key,
                   const CameraModel& cam, int flags, bool decode) {
  const fs::path file = resolve_in_capture(folder, rel, key);
  if (!decode) {
    check_image_path(file, key);
    return {};
  }
  cv::Mat img = read_image_file(file, flags, key);
  if (img.depth() != CV_8U) throw InputError(file.string(), "image must be 8-bit (" + key + ")");
  if (img.cols != cam.width || img.rows != cam.height)
    throw InputError(file.string(), "image is " + std::to_string(img.cols) + "x" +
                                        std::to_string(img.rows) + " but the camera is " +
                                        std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                                        " (" + key + ")");
  return img;
}

View read_view(const json& j, const std::string& path, const fs::path& folder,
               const CameraModel& capture_camera, bool allow_mask, bool decode) {
  View v;
  v.image_file = text(require(j, "image", path), path + ".image");
  v.camera_from_world = rigid_pose(require(j, "camera_from_world", path), path + ".camera_from_world");
  if (j.contains("camera")) v.camera = read_camera(j["camera"], path + ".camera");
  const CameraModel& cam = v.camera ? *v.camera : capture_camera;
  v.image = read_image(folder, v.image_file, path + ".image", cam, cv::IMREAD_UNCHANGED, decode);
  if (decode && v.image.channels() != 1 && v.image.channels() != 3) {
    if (v.image.channels() == 4) {
      cv::Mat bgr;
      cv::cvtColor(v.image, bgr, cv::COLOR_BGRA2BGR);
      v.image = bgr;
    } else {
      throw InputError((folder / v.image_file).string(), "image must be gray or BGR (" + path + ".image)");
    }
  }
  if (allow_mask && j.contains("mask")) {
    v.mask_file = text(j["mask"], path + ".mask");
    v.mask = read_image(folder, v.mask_file, path + ".mask", cam, cv::IMREAD_GRAYSCALE, decode);
    if (decode) cv::threshold(v.mask, v.mask, 127, 255, cv::THRESH_BINARY);
  }
  return v;
}

}  // namespace

std::vector<View> read_in_parallel(size_t n, const std::function<View(size_t)>& read) {
  std::vector<View> out(n);
  std::vector<std::exception_ptr> failed(n);
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    try {
      out[i] = read(i);
    } catch (...) {
      failed[i] = std::current_exception();
    }
  });
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
  return out;
}

Capture read_capture(const fs::path& folder, const ReadOptions& options) {
  const fs::path file = folder / "capture.json";
  return capture_from_json(read_json_file(file.string(), "(is this a capture folder?)"), folder, options);
}

Capture capture_from_json(const json& j, const fs::path& folder, const ReadOptions& options) {
  const fs::path file = folder / "capture.json";
  try {
    Capture c;
    const std::string format = text(require(j, "format", ""), "format");
    if (format != "capture/1") throw InputError("format", "unsupported format '" + format + "' (expected capture/1)");
    c.camera = read_camera(require(j, "camera", ""), "camera");

    const json& ws = require(j, "workspace", "");
    const auto lo = numbers(require(ws, "min", "workspace"), "workspace.min", 3);
    const auto hi = numbers(require(ws, "max", "workspace"), "workspace.max", 3);
    c.workspace.min = Eigen::Vector3d(lo[0], lo[1], lo[2]);
    c.workspace.max = Eigen::Vector3d(hi[0], hi[1], hi[2]);
    if ((c.workspace.max - c.workspace.min).minCoeff() <= 0)
      throw InputError("workspace", "max must exceed min on every axis");
    if (const double far = std::max(c.workspace.min.cwiseAbs().maxCoeff(), c.workspace.max.cwiseAbs().maxCoeff());
        far > limits::kMaxCoordinateMm)
      throw InputError("workspace", "a corner lies " + number_text(far) + " mm from the world origin, over the limit of " +
                                        number_text(limits::kMaxCoordinateMm) + " mm");

    if (j.contains("outside_image")) {
      const std::string o = text(j["outside_image"], "outside_image");
      if (o == "carve") c.outside_image = OutsideImage::Carve;
      else if (o == "keep") c.outside_image = OutsideImage::Keep;
      else throw InputError("outside_image", "must be \"carve\" or \"keep\", got '" + o + "'");
    }
    if (j.contains("robot_from_world")) c.robot_from_world = rigid_pose(j["robot_from_world"], "robot_from_world");
    if (j.contains("overview"))
      c.overview = read_view(j["overview"], "overview", folder, c.camera, false, options.decode_images);

    const json& views = require(j, "views", "");
    if (!views.is_array() || views.empty()) throw InputError("views", "need at least one view");
    if (views.size() > size_t(limits::kMaxViews))
      throw InputError("views", std::to_string(views.size()) + " views, over the limit of " +
                                    std::to_string(limits::kMaxViews));
    check_capture_pixels(j, c.camera);
    c.views = read_in_parallel(views.size(), [&](size_t i) {
      return read_view(views[i], "views[" + std::to_string(i) + "]", folder, c.camera, true, options.decode_images);
    });

    if (j.contains("laser")) {
      const json& l = j["laser"];
      Laser laser;
      const auto pl = numbers(require(l, "plane_in_camera", "laser"), "laser.plane_in_camera", 4);
      const Eigen::Vector3d n(pl[0], pl[1], pl[2]);
      if (std::abs(n.norm() - 1.0) > 1e-6)
        throw InputError("laser.plane_in_camera", "normal (nx, ny, nz) must be a unit vector");
      laser.plane_in_camera = Eigen::Vector4d(pl[0], pl[1], pl[2], pl[3]);
      // d is the plane's distance from the camera centre: a plane through it triangulates nothing.
      if (std::abs(pl[3]) < 1.0)
        throw InputError("laser.plane_in_camera", "the light plane passes within 1 mm of the camera centre (d = " +
                                                      number_text(pl[3]) + "), so no depth can be triangulated");
      if (std::abs(pl[3]) > limits::kMaxCoordinateMm)
        throw InputError("laser.plane_in_camera", "the light plane lies " + number_text(std::abs(pl[3])) +
                                                      " mm from the camera, over the limit of " +
                                                      number_text(limits::kMaxCoordinateMm) + " mm");
      if (l.contains("origin_in_camera")) {
        const auto o = numbers(l["origin_in_camera"], "laser.origin_in_camera", 3);
        laser.origin_in_camera = Eigen::Vector3d(o[0], o[1], o[2]);
      }
      if (l.contains("frames")) {
        const json& frames = l["frames"];
        if (!frames.is_array()) throw InputError("laser.frames", "expected an array");
        if (frames.size() > size_t(limits::kMaxLaserFrames))
          throw InputError("laser.frames", std::to_string(frames.size()) + " frames, over the limit of " +
                                               std::to_string(limits::kMaxLaserFrames));
        const bool decode = options.decode_images && options.decode_laser_frames;
        laser.frames = read_in_parallel(frames.size(), [&](size_t i) {
          View f = read_view(frames[i], "laser.frames[" + std::to_string(i) + "]", folder, c.camera, false, decode);
          if (decode && f.image.channels() != 3)
            throw InputError((folder / f.image_file).string(), "laser frame must be 8-bit BGR");
          return f;
        });
      }
      c.laser = std::move(laser);
    }
    if (j.contains("truth")) {
      const json& t = j["truth"];
      Truth truth;
      truth.mesh_file = text(require(t, "mesh", "truth"), "truth.mesh");
      const fs::path mesh = resolve_in_capture(folder, truth.mesh_file, "truth.mesh");
      require_regular_file(mesh, "mesh file", "truth.mesh");
      if (t.contains("world_from_object"))
        truth.world_from_object = rigid_pose(t["world_from_object"], "truth.world_from_object");
      if (t.contains("objects")) {
        const json& objects = t["objects"];
        if (!objects.is_array()) throw InputError("truth.objects", "expected an array of objects");
        for (size_t k = 0; k < objects.size(); ++k) {
          const std::string key = "truth.objects[" + std::to_string(k) + "]";
          const json& o = objects[k];
          Truth::Object to;
          to.mesh_file = text(require(o, "mesh", key), key + ".mesh");
          require_regular_file(resolve_in_capture(folder, to.mesh_file, key + ".mesh"), "mesh file", key + ".mesh");
          if (o.contains("name")) to.name = text(o["name"], key + ".name");
          if (o.contains("world_from_object"))
            to.world_from_object = rigid_pose(o["world_from_object"], key + ".world_from_object");
          truth.objects.push_back(std::move(to));
        }
      }
      c.truth = truth;
    }
    return c;
  } catch (const InputError& e) {
    // Keys are named relative to capture.json: say which capture.json.
    const std::string inside = (folder / "").string();  // "c/": a file of the capture is named already
    if (e.where().rfind(inside, 0) == 0) throw;
    throw InputError(file.string() + ": " + e.where(), e.detail());
  }
}

cv::Mat load_laser_frame(const fs::path& folder, const Capture& c, size_t i) {
  const View& f = c.laser->frames.at(i);
  const std::string key = "laser.frames[" + std::to_string(i) + "].image";
  cv::Mat img = read_image(folder, f.image_file, key, c.camera_of(f), cv::IMREAD_UNCHANGED, true);
  if (img.channels() != 3) throw InputError((folder / f.image_file).string(), "laser frame must be 8-bit BGR");
  return img;
}

namespace {


void write_png(const fs::path& file, const cv::Mat& img) { write_png_file(file, img, 9); }

std::string numbered(const char* dir, int i, int digits, const char* ext = ".png") {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s/%0*d%s", dir, digits, i, ext);
  return buf;
}

}  // namespace

void write_capture(const Capture& c, const fs::path& folder,
                   const std::function<void(const fs::path&)>& extra_files) {
  OutputFolder folder_out(folder, {"capture.json"});
  const fs::path tmp = folder_out.path();
  {
    json j;
    j["format"] = "capture/1";
    j["camera"] = camera_json(c.camera);
    j["workspace"] = {{"min", vector_json(c.workspace.min)}, {"max", vector_json(c.workspace.max)}};
    j["outside_image"] = c.outside_image == OutsideImage::Carve ? "carve" : "keep";
    if (c.robot_from_world) j["robot_from_world"] = pose_json(*c.robot_from_world);
    auto view_json = [&](const View& v, const std::string& image, const std::string& mask) {
      json vj;
      vj["image"] = image;
      vj["camera_from_world"] = pose_json(v.camera_from_world);
      if (v.camera) vj["camera"] = camera_json(*v.camera);
      write_png(tmp / image, v.image);
      if (!v.mask.empty()) {
        vj["mask"] = mask;
        write_png(tmp / mask, v.mask);
      }
      return vj;
    };
    if (c.overview) {
      const std::string name = c.overview->image_file.empty() ? "overview.png" : c.overview->image_file;
      j["overview"] = view_json(*c.overview, name, "");
    }
    j["views"] = json::array();
    for (size_t i = 0; i < c.views.size(); ++i) {
      const View& v = c.views[i];
      const std::string image = v.image_file.empty() ? numbered("views", int(i), 2) : v.image_file;
      const std::string mask = v.mask_file.empty() ? numbered("masks", int(i), 2) : v.mask_file;
      j["views"].push_back(view_json(v, image, mask));
    }
    if (c.laser) {
      json lj;
      lj["plane_in_camera"] = vector_json(c.laser->plane_in_camera);
      if (c.laser->origin_in_camera) lj["origin_in_camera"] = vector_json(*c.laser->origin_in_camera);
      lj["frames"] = json::array();
      for (size_t i = 0; i < c.laser->frames.size(); ++i) {
        const View& f = c.laser->frames[i];
        const std::string image = f.image_file.empty() ? numbered("laser", int(i), 3) : f.image_file;
        lj["frames"].push_back(view_json(f, image, ""));
      }
      j["laser"] = lj;
    }
    if (c.truth) {
      j["truth"] = {{"mesh", c.truth->mesh_file}, {"world_from_object", pose_json(c.truth->world_from_object)}};
      for (const Truth::Object& o : c.truth->objects)
        j["truth"]["objects"].push_back(
            {{"name", o.name}, {"mesh", o.mesh_file}, {"world_from_object", pose_json(o.world_from_object)}});
    }
    if (extra_files) extra_files(tmp);
    write_file_atomically(tmp / "capture.json", j.dump(2) + "\n");
  }
  folder_out.commit();
}

}  // namespace beamgrasp::io
