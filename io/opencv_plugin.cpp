#include "io/opencv_plugin.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <vector>

#include <spdlog/spdlog.h>

#include "base/error.hpp"

namespace beamgrasp::io::opencv_plugin {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFile = "libbeamgrasp_opencv_io.so";
constexpr int kAbi = 1;

struct Plugin {
  bool (*imread)(const char*, int, cv::Mat*, std::string*) = nullptr;
  void* (*video_open)(const char*) = nullptr;
  bool (*video_read)(void*, cv::Mat*) = nullptr;
  void (*video_close)(void*) = nullptr;
  std::string error;  // why it could not be loaded, naming every place looked in
};

std::atomic<bool> in_process{false};

// Where to look, first match wins: a user's own choice; PREFIX/LIBDIR/beamgrasp above the object
// this code is in (PREFIX/bin/beamgrasp, or the Python module under PREFIX/lib/python3/...), so an
// installed prefix works wherever it is moved; the build tree; the prefix it was configured for.
std::vector<fs::path> search_dirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("BEAMGRASP_PLUGIN_DIR"); env && *env) dirs.emplace_back(env);
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&search_dirs), &info) && info.dli_fname) {
    std::error_code ec;
    fs::path up = fs::weakly_canonical(fs::path(info.dli_fname), ec).parent_path();
    for (int level = 0; level < 4 && up.has_relative_path(); ++level, up = up.parent_path())
      dirs.push_back(up / BEAMGRASP_PLUGIN_LIBDIR / "beamgrasp");
  }
  dirs.emplace_back(BEAMGRASP_PLUGIN_BUILD_DIR);
  dirs.emplace_back(BEAMGRASP_PLUGIN_INSTALL_DIR);
  return dirs;
}

template <class F>
bool resolve(void* handle, const char* name, F& f) {
  f = reinterpret_cast<F>(::dlsym(handle, name));
  return f != nullptr;
}

Plugin load() {
  Plugin p;
  std::string looked;
  for (const fs::path& dir : search_dirs()) {
    const fs::path file = dir / kFile;
    looked += (looked.empty() ? "" : ", ") + file.string();
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) continue;
    // RTLD_LOCAL: OpenCV's own libraries are already global (the engine links core and imgproc);
    // nothing of the plugin's needs to be seen by anything else.
    void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = ::dlerror();
      p.error = file.string() + " does not load: " + (why ? why : "?");
      return p;
    }
    int (*abi)() = nullptr;
    if (!resolve(handle, "beamgrasp_opencv_io_abi", abi) || abi() != kAbi || !resolve(handle, "beamgrasp_imread", p.imread) ||
        !resolve(handle, "beamgrasp_video_open", p.video_open) || !resolve(handle, "beamgrasp_video_read", p.video_read) ||
        !resolve(handle, "beamgrasp_video_close", p.video_close)) {
      p = Plugin{};
      p.error = file.string() + " is from another build of beamgrasp (its interface differs): build again";
      return p;
    }
    in_process = true;
    spdlog::debug("OpenCV plugin: {}", file.string());
    return p;  // never unloaded: OpenCV's codecs keep state for the process's life
  }
  p.error = std::string(kFile) + " is not in " + looked + " (set BEAMGRASP_PLUGIN_DIR to the folder that holds it)";
  return p;
}

const Plugin& plugin(const std::string& key, const std::string& needed_for) {
  static const Plugin p = load();
  if (!p.imread) throw InputError(key, needed_for + " needs OpenCV's plugin, and " + p.error);
  return p;
}

}  // namespace

cv::Mat imread(const fs::path& file, int flags, std::string& complaints, const std::string& key) {
  const Plugin& p = plugin(file.string(), "decoding this image (" + key + ", not PNG)");
  cv::Mat img;
  p.imread(file.c_str(), flags, &img, &complaints);
  return img;
}

bool loaded() { return in_process; }

VideoSource::VideoSource(const std::string& source) {
  const Plugin& p = plugin("camera " + source, "a camera through OpenCV's VideoCapture");
  capture_ = p.video_open(source.c_str());
  if (!capture_) throw InputError("camera " + source, "cannot be opened by OpenCV's VideoCapture");
}

VideoSource::~VideoSource() {
  if (capture_) plugin("camera", "closing a camera").video_close(capture_);
}

bool VideoSource::read(cv::Mat& frame) { return plugin("camera", "a camera").video_read(capture_, &frame); }

}  // namespace beamgrasp::io::opencv_plugin
