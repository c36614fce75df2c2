// OpenCV's imgcodecs (every image format but PNG) and videoio (cameras, video files), loaded into
// the process on first use. Debian builds them against GDAL, GDCM, FFmpeg, GStreamer and more:
// about 220 shared libraries, 60 MB resident in a process that links them, before it does any
// work. A capture is PNG (io/png_codec.hpp reads it), so `beamgrasp plan` never loads them.
//
// The plugin is libbeamgrasp_opencv_io.so (io/plugin/opencv_io_plugin.cpp), looked for in
// $BEAMGRASP_PLUGIN_DIR, then in PREFIX/lib/beamgrasp/ of the installed program (or Python module)
// running, then in the build tree.
#pragma once

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

namespace beamgrasp::io::opencv_plugin {

// cv::imread(file, flags). An empty Mat when OpenCV cannot decode it, with OpenCV's own message
// (if it threw one) in `complaints`. Throws InputError naming `key` when the plugin is missing.
cv::Mat imread(const std::filesystem::path& file, int flags, std::string& complaints, const std::string& key);

// Whether the plugin has been loaded into this process (what the memory tests look at).
bool loaded();

// A cv::VideoCapture inside the plugin: a device index ("0") or anything VideoCapture opens.
class VideoSource {
 public:
  // Throws InputError("camera SOURCE", ...) when it cannot be opened or the plugin is missing.
  explicit VideoSource(const std::string& source);
  ~VideoSource();
  VideoSource(const VideoSource&) = delete;
  VideoSource& operator=(const VideoSource&) = delete;
  // The next frame, false when none comes.
  bool read(cv::Mat& frame);

 private:
  void* capture_ = nullptr;
};

}  // namespace beamgrasp::io::opencv_plugin
