// The engine from Python: load a capture, model it, plan on the model, or stream a model as the
// arm delivers its views and laser frames. The settings are the command line's words
// (app/model_settings.hpp), so that Python and `beamgrasp plan` model and plan a capture alike.
// Errors are raised as Python exceptions with the CLI's messages; the long calls release the GIL.
#include <array>
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "app/model_settings.hpp"
#include "base/error.hpp"
#include "engine/core/process_memory.hpp"
#include "engine/grasp/grasp.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/pipeline/plan_capture.hpp"
#include "io/capture_io.hpp"
#include "io/grasp_io.hpp"
#include "io/image_file.hpp"
#include "io/limits.hpp"
#include "io/png_codec.hpp"
#include "python/bindings.hpp"
#include "robot/serial/robot_error.hpp"

namespace beamgrasp::python {

namespace {

using Capture_ptr = std::shared_ptr<const Capture>;

// A model and what it was made from (plan needs both).
struct PyModel {
  Capture_ptr capture;
  app::ModelOptions options;
  ModelResult result;
};

struct PyGrasp {
  Pose world_from_tool;
  std::optional<Pose> robot_from_tool;  // where the capture gives robot_from_world
  double width, common_area, robustness, approach_opening;
  bool force_closure;
  std::array<double, 2> inward_excess;                  // mm, per contact (engine/observe/inward_excess.hpp)
  double gravity_lever_mm;                              // the weight's arm about the closing line
  std::vector<std::pair<std::string, Pose>> waypoints;  // approach, grasp, lift (world_from_tool)
  std::vector<double> openings;                         // the jaw gap at each waypoint
};

app::ModelOptions options_from(double beam_size, const std::string& carve, const std::string& surface, bool paper,
                               const std::string& register_views, int silhouette_margin_px) {
  const auto check = [](const std::string& key, const std::string& v, std::initializer_list<const char*> allowed) {
    for (const char* a : allowed)
      if (v == a) return;
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    throw InputError(key, "'" + v + "' is not one of " + list);
  };
  if (!(beam_size >= 0.25 && beam_size <= 20)) throw InputError("beam_size", "must be in 0.25 .. 20 mm");
  check("carve", carve, {"contour", "lattice"});
  check("surface", surface, {"ends", "silhouettes", "auto"});
  check("register_views", register_views, {"off", "on", "auto"});
  if (silhouette_margin_px > 10) throw InputError("silhouette_margin_px", "must be at most 10");
  app::ModelOptions o;
  o.beam_size = beam_size;
  o.carve = carve;
  o.surface = surface;
  o.paper = paper;
  o.register_views = register_views;
  o.silhouette_margin_px = silhouette_margin_px;
  return o;
}

py::array_t<double> vertices_of(const TriangleMesh& m) {
  py::array_t<double> a({py::ssize_t(m.vertices.size()), py::ssize_t(3)});
  auto v = a.mutable_unchecked<2>();
  for (size_t i = 0; i < m.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v(py::ssize_t(i), k) = m.vertices[i][k];
  return a;
}

py::array_t<std::int32_t> faces_of(const TriangleMesh& m) {
  py::array_t<std::int32_t> a({py::ssize_t(m.triangles.size()), py::ssize_t(3)});
  auto f = a.mutable_unchecked<2>();
  for (size_t i = 0; i < m.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) f(py::ssize_t(i), k) = m.triangles[i][k];
  return a;
}

// None (the default gripper), a gripper file's path, or a dict of its keys (mm).
Gripper gripper_of(const py::object& g) {
  if (g.is_none()) return Gripper{};
  if (py::isinstance<py::str>(g)) return io::read_gripper(g.cast<std::string>());
  if (py::isinstance<py::dict>(g)) {
    const std::string text = py::module_::import("json").attr("dumps")(g).cast<std::string>();
    return io::gripper_from_json(nlohmann::json::parse(text), "gripper");
  }
  throw InputError("gripper", "give None, a gripper file's path, or a dict of its keys");
}

std::vector<PyGrasp> plan_model(const PyModel& model, const py::object& gripper_arg, int top, unsigned seed) {
  if (top < 1 || top > 100) throw InputError("top", "must be in 1 .. 100");
  const Gripper gripper = gripper_of(gripper_arg);
  PlanSettings ps = app::plan_settings(model.options);
  ps.top_k = top;
  ps.seed = seed;
  PlanResult plan;
  {
    py::gil_scoped_release release;
    plan = plan_on_model(*model.capture, model.result, gripper, ps);
  }
  if (plan.grasps.empty()) throw PipelineError("no grasp: " + plan.reason);
  std::vector<PyGrasp> out;
  for (const Grasp& g : plan.grasps) {
    PyGrasp p{g.world_from_tool, std::nullopt, g.width, g.common_area, g.robustness,
              opening_on_approach(g, gripper), g.force_closure, {g.inward_excess[0], g.inward_excess[1]},
              g.gravity_lever_mm, {}, {}};
    if (model.capture->robot_from_world) p.robot_from_tool = *model.capture->robot_from_world * g.world_from_tool;
    for (const Waypoint& w : grasp_waypoints(g, gripper, ps)) {
      p.waypoints.emplace_back(w.name, w.world_from_tool);
      p.openings.push_back(w.opening);
    }
    out.push_back(std::move(p));
  }
  return out;
}

const View& view_of(const std::vector<View>& views, int i, const std::string& key) {
  if (i < 0 || size_t(i) >= views.size())
    throw InputError(key, "index " + std::to_string(i) + " outside 0 .. " + std::to_string(int(views.size()) - 1));
  return views[size_t(i)];
}

const std::vector<View>& laser_frames_of(const Capture& c) {
  static const std::vector<View> none;
  return c.laser ? c.laser->frames : none;
}

py::dict camera_dict(const CameraModel& cam) {
  py::dict d;
  d["width"] = cam.width;
  d["height"] = cam.height;
  d["K"] = cam.K;
  d["dist"] = std::vector<double>(cam.dist.begin(), cam.dist.end());
  return d;
}

// The streaming model's capture: the camera, workspace and laser plane a script knows from its
// calibration and its views plan, and how many views and laser frames will arrive.
Capture stream_capture(const py::dict& camera, const Eigen::Vector3d& workspace_min, const Eigen::Vector3d& workspace_max,
                       int views, int laser_frames, const std::optional<Eigen::Vector4d>& laser_plane,
                       const std::optional<Eigen::Vector3d>& laser_origin, const std::string& outside_image) {
  Capture c;
  if (outside_image != "carve" && outside_image != "keep") throw InputError("outside_image", "must be carve or keep");
  c.outside_image = outside_image == "keep" ? OutsideImage::Keep : OutsideImage::Carve;
  nlohmann::json cj;
  for (const char* key : {"width", "height"})
    if (camera.contains(key)) cj[key] = camera[key].cast<int>();
  if (camera.contains("K")) {
    const Eigen::Matrix3d K = camera["K"].cast<Eigen::Matrix3d>();
    cj["K"] = nlohmann::json::array();
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) cj["K"].push_back(K(r, k));
  }
  if (camera.contains("dist")) cj["dist"] = camera["dist"].cast<std::vector<double>>();
  c.camera = io::read_camera(cj, "camera");
  if (!(workspace_min.array() < workspace_max.array()).all())
    throw InputError("workspace", "each of workspace_min's coordinates must be below workspace_max's");
  c.workspace = {workspace_min, workspace_max};
  if (views < 1 || views > io::limits::kMaxViews) throw InputError("views", "must be in 1 .. 256");
  if (laser_frames < 0 || laser_frames > io::limits::kMaxLaserFrames) throw InputError("laser_frames", "must be in 0 .. 20000");
  c.views.resize(size_t(views));
  if (laser_frames > 0) {
    if (!laser_plane) throw InputError("laser_plane", "laser frames need the light plane (nx, ny, nz, d) in the camera");
    c.laser = Laser{};
    c.laser->plane_in_camera = *laser_plane;
    c.laser->origin_in_camera = laser_origin;
    c.laser->frames.resize(size_t(laser_frames));
  }
  return c;
}

// ModelStream (engine/model/model_pipeline.hpp) over a capture it owns. Without laser frames (a
// real photograph set) finish() runs the rounds of multi-view segmentation as `model` does, each
// fed the views the capture kept; a stream with laser frames keeps only their stripes, so it
// cannot be fed again, and it segments once with the last round's settings.
class PyModelStream {
 public:
  PyModelStream(Capture capture, app::ModelOptions options)
      : capture_(std::make_shared<Capture>(std::move(capture))), options_(std::move(options)),
        settings_(app::model_settings(options_)),
        rounds_(!capture_->laser),
        stream_(std::make_unique<ModelStream>(*capture_, rounds_ ? first_round_settings(settings_) : settings_)) {}

  void add_view(int index, const py::array& image, const Pose& camera_from_world) {
    // Copied: the capture keeps the view, as a capture read from a folder does.
    View v = view_at(index, capture_->views.size(), "views", image_from_array(image, "views[" + std::to_string(index) + "]"),
                     camera_from_world);
    // The capture holds what arrived, as a capture read from a folder does: the stream and the
    // plan read the views' poses (and images) from it.
    capture_->views[size_t(index)] = v;
    py::gil_scoped_release release;
    stream_->add_view(size_t(index), v);
  }
  void add_laser_frame(int index, const py::array& image, const Pose& camera_from_world) {
    const size_t n = capture_->laser ? capture_->laser->frames.size() : 0;
    // Over the array's memory: the stream keeps a frame's stripe, not its image.
    const ArrayImage frame = image_over_array(image, "laser.frames[" + std::to_string(index) + "]");
    View v = view_at(index, n, "laser.frames", frame.image, camera_from_world);
    capture_->laser->frames[size_t(index)].camera_from_world = camera_from_world;  // its image is not kept
    py::gil_scoped_release release;
    stream_->add_laser_frame(size_t(index), v);
  }
  PyModel finish() {
    if (!stream_) throw PipelineError("the stream was finished already");
    ModelResult r = [&] {
      py::gil_scoped_release release;
      ModelResult first = std::move(*stream_).finish();  // reset below: its beam data moves into the result
      if (!rounds_) return first;
      return segment_again_by_colour(*capture_, std::move(first), settings_,
                                     [&](ModelStream& again) { again.add_views(capture_->views); });
    }();
    stream_.reset();
    return PyModel{capture_, options_, std::move(r)};
  }

 private:
  View view_at(int index, size_t count, const std::string& key, const cv::Mat& image, const Pose& pose) const {
    if (!stream_) throw PipelineError("the stream was finished already");
    if (index < 0 || size_t(index) >= count)
      throw InputError(key, "index " + std::to_string(index) + " outside 0 .. " + std::to_string(int(count) - 1));
    View v;
    v.image = image;
    v.camera_from_world = pose;
    if (v.image.cols != capture_->camera.width || v.image.rows != capture_->camera.height)
      throw InputError(key + "[" + std::to_string(index) + "]", "the image is not the camera's size");
    return v;
  }

  std::shared_ptr<Capture> capture_;
  app::ModelOptions options_;
  ModelSettings settings_;
  bool rounds_;  // no laser frames: finish() can feed the views again
  std::unique_ptr<ModelStream> stream_;
};

// The installed module finds the arm's URDF under PREFIX/share/beamgrasp (robot/arm/kinematics.cpp
// looks beside the running program, which is python here).
void find_data_dir() {
  if (std::getenv("BEAMGRASP_DATA_DIR")) return;
  Dl_info info{};
  if (!dladdr(reinterpret_cast<void*>(&find_data_dir), &info) || !info.dli_fname) return;
  std::filesystem::path p = std::filesystem::path(info.dli_fname).parent_path();
  for (int up = 0; up < 5 && !p.empty(); ++up, p = p.parent_path()) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(p / "share" / "beamgrasp" / "crs_f3_like.urdf", ec)) {
      setenv("BEAMGRASP_DATA_DIR", (p / "share" / "beamgrasp").c_str(), 0);
      return;
    }
  }
}

}  // namespace

ArrayImage image_over_array(const py::array& a, const std::string& what) {
  if (!py::isinstance<py::array_t<std::uint8_t>>(a))
    throw InputError(what, "an image must be a uint8 NumPy array");
  ArrayImage out{py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(a), {}};
  const auto& c = out.array;
  if (!(c.ndim() == 2 || (c.ndim() == 3 && (c.shape(2) == 3 || c.shape(2) == 1))) || c.shape(0) < 1 || c.shape(1) < 1 ||
      c.shape(0) > io::limits::kMaxImageSide || c.shape(1) > io::limits::kMaxImageSide)
    throw InputError(what, "an image must be H x W (gray) or H x W x 3 (BGR), each side 1 .. 16384");
  const int channels = c.ndim() == 3 ? int(c.shape(2)) : 1;
  out.image = cv::Mat(int(c.shape(0)), int(c.shape(1)), CV_8UC(channels), const_cast<std::uint8_t*>(c.data()));
  return out;
}

cv::Mat image_from_array(const py::array& a, const std::string& what) { return image_over_array(a, what).image.clone(); }

py::array_t<std::uint8_t> array_from_image(const cv::Mat& img) {
  const cv::Mat c = img.isContinuous() ? img : img.clone();
  std::vector<py::ssize_t> shape{c.rows, c.cols};
  if (c.channels() > 1) shape.push_back(c.channels());
  py::array_t<std::uint8_t> a(shape);
  std::memcpy(a.mutable_data(), c.data, c.total() * c.elemSize());
  return a;
}

void define_engine(py::module_& m) {
  py::class_<Capture, std::shared_ptr<Capture>>(m, "Capture", "A capture folder (capture-format.md), decoded")
      .def_property_readonly("views", [](const Capture& c) { return c.views.size(); })
      .def_property_readonly("laser_frames", [](const Capture& c) { return c.laser ? c.laser->frames.size() : 0; })
      .def_property_readonly("workspace", [](const Capture& c) { return py::make_tuple(c.workspace.min, c.workspace.max); })
      .def_property_readonly("camera_K", [](const Capture& c) { return c.camera.K; })
      .def_property_readonly("image_size", [](const Capture& c) { return py::make_tuple(c.camera.width, c.camera.height); })
      .def_property_readonly("robot_from_world", [](const Capture& c) { return c.robot_from_world; })
      .def_property_readonly("camera", [](const Capture& c) { return camera_dict(c.camera); })
      .def_property_readonly("laser_plane",
                             [](const Capture& c) { return c.laser ? std::optional(c.laser->plane_in_camera) : std::nullopt; })
      .def_property_readonly("laser_origin",
                             [](const Capture& c) { return c.laser ? c.laser->origin_in_camera : std::nullopt; })
      .def_property_readonly("outside_image",
                             [](const Capture& c) { return c.outside_image == OutsideImage::Keep ? "keep" : "carve"; })
      .def("view_image", [](const Capture& c, int i) { return array_from_image(view_of(c.views, i, "views").image); })
      .def("view_pose", [](const Capture& c, int i) { return view_of(c.views, i, "views").camera_from_world; })
      .def("laser_image",
           [](const Capture& c, int i) { return array_from_image(view_of(laser_frames_of(c), i, "laser.frames").image); })
      .def("laser_pose",
           [](const Capture& c, int i) { return view_of(laser_frames_of(c), i, "laser.frames").camera_from_world; });

  m.def(
      "load_capture",
      [](const std::string& dir) {
        auto c = std::make_shared<Capture>();
        py::gil_scoped_release release;
        *c = io::read_capture(dir);
        return c;
      },
      py::arg("dir"), "Reads a capture folder (capture-format.md); raises InputError naming the file and key at fault");

  py::class_<PyModel>(m, "Model", "A model: the closed mesh (world, mm) and the stages' times")
      .def_property_readonly("vertices", [](const PyModel& p) { return vertices_of(p.result.mesh); })
      .def_property_readonly("faces", [](const PyModel& p) { return faces_of(p.result.mesh); })
      .def_property_readonly("beams", [](const PyModel& p) { return p.result.beams.beam_count(); })
      .def_property_readonly("non_empty_beams", [](const PyModel& p) { return p.result.combined.non_empty(); })
      .def_property_readonly("laser_points", [](const PyModel& p) { return p.result.laser.surface.size(); })
      .def_property_readonly("warnings", [](const PyModel& p) { return p.result.warnings; })
      .def_property_readonly(
          "segmentation_rounds", [](const PyModel& p) { return p.result.rounds.size(); },
          "rounds of multi-view segmentation run (views segmented by colour, segmented again where the others "
          "prove pixels empty)")
      .def_property_readonly("timings_ms", [](const PyModel& p) {
        const ModelTimings& t = p.result.ms;
        return std::map<std::string, double>{{"silhouettes", t.silhouettes}, {"carve", t.carve}, {"laser", t.laser},
                                             {"combine", t.combine}, {"mesh", t.mesh}};
      });

  m.def(
      "model",
      [](const Capture_ptr& capture, double beam_size, const std::string& carve, const std::string& surface, bool paper,
         const std::string& register_views, int silhouette_margin_px) {
        app::ModelOptions o = options_from(beam_size, carve, surface, paper, register_views, silhouette_margin_px);
        const ModelSettings s = app::model_settings(o);
        ModelResult r = [&] {
          py::gil_scoped_release release;
          return build_model(*capture, s);
        }();
        return PyModel{capture, std::move(o), std::move(r)};
      },
      py::arg("capture"), py::arg("beam_size") = 2.0, py::arg("carve") = app::ModelOptions{}.carve,
      py::arg("surface") = app::ModelOptions{}.surface, py::arg("paper") = false, py::arg("register_views") = "off",
      py::arg("silhouette_margin_px") = -1,
      "Models a capture as `beamgrasp model` does, with the same option words (carve='contour' or 'lattice', ...)");

  py::class_<PyGrasp>(m, "Grasp", "A planned grasp (grasp-format.md): poses are 4x4 NumPy arrays, mm")
      .def_readonly("world_from_tool", &PyGrasp::world_from_tool)
      .def_readonly("robot_from_tool", &PyGrasp::robot_from_tool)
      .def_readonly("width", &PyGrasp::width)
      .def_readonly("common_area", &PyGrasp::common_area)
      .def_readonly("robustness", &PyGrasp::robustness)
      .def_readonly("force_closure", &PyGrasp::force_closure)
      .def_readonly("approach_opening", &PyGrasp::approach_opening)
      .def_readonly("inward_excess", &PyGrasp::inward_excess,
                    "mm per contact: how far the true surface may lie inside the model under each pad")
      .def_readonly("gravity_lever_mm", &PyGrasp::gravity_lever_mm,
                    "mm: the arm of the part's weight about the closing line (the model's centroid)")
      .def_readonly("openings", &PyGrasp::openings)
      .def_readonly("waypoints", &PyGrasp::waypoints);

  m.def(
      "encode_png",
      [](const py::array& image, int compression) {
        if (compression < -1 || compression > 9) throw InputError("compression", "must be in -1 .. 9");
        const ArrayImage img = image_over_array(image, "image");
        std::vector<unsigned char> bytes;
        {
          py::gil_scoped_release release;
          // -1: OpenCV's own choice (level 1 with zlib's run-length strategy: the quickest here).
          bytes = io::encode_png(img.image, compression);
        }
        return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      },
      py::arg("image"), py::arg("compression") = -1,
      "PNG bytes of an 8-bit image (H x W gray or H x W x 3 BGR); compression 0 .. 9 is zlib's level, -1 OpenCV's "
      "default (the quickest)");
  m.def(
      "write_png",
      [](const std::string& path, const py::array& image) {
        const cv::Mat img = image_from_array(image, path);
        py::gil_scoped_release release;
        io::write_png_file(path, img);
      },
      py::arg("path"), py::arg("image"), "Writes a PNG file through a temporary name, then renames it");

  m.def("plan", &plan_model, py::arg("model"), py::arg("gripper") = py::none(), py::arg("top") = 1,
        py::arg("seed") = 1u,
        "The `top` best grasps on a model, best first, as `beamgrasp plan` ranks them (gripper: None, a gripper "
        "JSON file's path, or a dict of its keys, mm); raises PipelineError when there is none, saying why");

  py::class_<PyModelStream>(m, "ModelStream",
                            "Models while the arm moves: add each view and laser frame as it is taken, then finish()")
      .def(py::init([](const py::dict& camera, const Eigen::Vector3d& workspace_min, const Eigen::Vector3d& workspace_max,
                       int views, int laser_frames, const std::optional<Eigen::Vector4d>& laser_plane,
                       const std::optional<Eigen::Vector3d>& laser_origin, const std::string& outside_image,
                       double beam_size, const std::string& carve, const std::string& surface, bool paper) {
             return PyModelStream(stream_capture(camera, workspace_min, workspace_max, views, laser_frames, laser_plane,
                                                 laser_origin, outside_image),
                                  options_from(beam_size, carve, surface, paper, "off", -1));
           }),
           py::arg("camera"), py::arg("workspace_min"), py::arg("workspace_max"), py::arg("views"),
           py::arg("laser_frames") = 0, py::arg("laser_plane") = std::nullopt, py::arg("laser_origin") = std::nullopt,
           py::arg("outside_image") = "carve", py::arg("beam_size") = 2.0,
           py::arg("carve") = app::ModelOptions{}.carve, py::arg("surface") = app::ModelOptions{}.surface, py::arg("paper") = false,
           "camera: {'width', 'height', 'K' (3x3), 'dist' (k1 k2 p1 p2 k3)}; laser_plane: (nx, ny, nz, d) in the camera")
      .def("add_view", &PyModelStream::add_view, py::arg("index"), py::arg("image"), py::arg("camera_from_world"))
      .def("add_laser_frame", &PyModelStream::add_laser_frame, py::arg("index"), py::arg("image"),
           py::arg("camera_from_world"))
      .def("finish", &PyModelStream::finish);
}

}  // namespace beamgrasp::python

PYBIND11_MODULE(beamgrasp, m) {
  namespace bp = beamgrasp::python;
  bp::find_data_dir();
  // As the program does (engine/core/process_memory.hpp): image-sized buffers freed and taken again
  // without page faults (bench/python_stream_bench.py measures the difference). BEAMGRASP_KEEP_FREED_MEMORY=0
  // leaves the interpreter's allocator as it was.
  if (const char* keep = std::getenv("BEAMGRASP_KEEP_FREED_MEMORY"); !keep || std::string(keep) != "0")
    beamgrasp::keep_freed_memory();
  m.doc() = "beamgrasp: model and grasp an unknown object from a wrist camera and a wrist line laser";
  m.attr("__version__") = BEAMGRASP_VERSION;
  // The program's errors, as Python exceptions with the same messages; registered base first.
  static bp::py::exception<beamgrasp::Error> error(m, "Error", PyExc_RuntimeError);
  static bp::py::exception<beamgrasp::InputError> input_error(m, "InputError", error.ptr());
  static bp::py::exception<beamgrasp::PipelineError> pipeline_error(m, "PipelineError", error.ptr());
  static bp::py::exception<beamgrasp::robot::RobotError> robot_error(m, "RobotError", error.ptr());
  static bp::py::exception<beamgrasp::robot::MotionError> motion_error(m, "MotionError", robot_error.ptr());
  bp::py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const beamgrasp::robot::MotionError& e) {
      motion_error(e.what());
    } catch (const beamgrasp::robot::RobotError& e) {
      robot_error(e.what());
    } catch (const beamgrasp::InputError& e) {
      input_error(e.what());
    } catch (const beamgrasp::PipelineError& e) {
      pipeline_error(e.what());
    } catch (const beamgrasp::Error& e) {
      error(e.what());
    }
  });
  m.def("data_dir", [] {
    const char* d = std::getenv("BEAMGRASP_DATA_DIR");
    return std::string(d ? d : "");
  }, "Where the module finds its data (the arm's URDF): PREFIX/share/beamgrasp when installed");
  bp::define_engine(m);
  bp::py::module_ sim = m.def_submodule("sim", "The simulated workcell (the reference robot bridge serves it)");
  bp::define_sim(sim);
  bp::py::module_::import("sys").attr("modules")["beamgrasp.sim"] = sim;
}
