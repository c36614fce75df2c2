// libbeamgrasp_opencv_io.so: the parts of OpenCV that pull a couple of hundred shared libraries
// with them (imgcodecs, videoio), behind a C interface that io/opencv_plugin.cpp loads with dlopen
// on first use. It links only OpenCV, so loading it brings nothing of beamgrasp twice.
#include <algorithm>
#include <cctype>
#include <exception>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#define BEAMGRASP_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

// The interface's version: the loader refuses a plugin from another build of it.
BEAMGRASP_PLUGIN_EXPORT int beamgrasp_opencv_io_abi() noexcept { return 1; }

BEAMGRASP_PLUGIN_EXPORT bool beamgrasp_imread(const char* path, int flags, cv::Mat* out,
                                              std::string* complaints) noexcept {
  try {
    *out = cv::imread(path, flags);
  } catch (const std::exception& e) {
    *complaints = e.what();
    out->release();
  }
  return !out->empty();
}

BEAMGRASP_PLUGIN_EXPORT void* beamgrasp_video_open(const char* source) noexcept {
  try {
    const std::string s = source;
    const bool index = !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
    auto* capture = new cv::VideoCapture;
    const bool ok = index ? capture->open(std::stoi(s)) : capture->open(s);
    if (ok && capture->isOpened()) return capture;
    delete capture;
  } catch (const std::exception&) {
  }
  return nullptr;
}

BEAMGRASP_PLUGIN_EXPORT bool beamgrasp_video_read(void* capture, cv::Mat* frame) noexcept {
  try {
    return static_cast<cv::VideoCapture*>(capture)->read(*frame) && !frame->empty();
  } catch (const std::exception&) {
    return false;
  }
}

BEAMGRASP_PLUGIN_EXPORT void beamgrasp_video_close(void* capture) noexcept {
  delete static_cast<cv::VideoCapture*>(capture);
}
