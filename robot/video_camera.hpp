// A real camera through OpenCV's VideoCapture (a V4L2 device index or a path/URL), time-stamped
// on the host's clock. VideoCapture lives in OpenCV's plugin (io/opencv_plugin.hpp), loaded when
// the first camera opens.
#pragma once

#include <chrono>
#include <string>

#include <memory>

#include "io/opencv_plugin.hpp"
#include "robot/interfaces.hpp"

namespace beamgrasp::robot {

class VideoCamera : public Camera {
 public:
  // `source`: a device index ("0") or anything VideoCapture opens. Throws InputError naming it
  // when it cannot be opened.
  explicit VideoCamera(const std::string& source, double fps = 30.0);
  Frame grab() override;  // throws PipelineError when no frame comes
  double frame_period_s() const override { return 1.0 / fps_; }

 private:
  std::unique_ptr<io::opencv_plugin::VideoSource> capture_;
  std::string source_;
  double fps_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace beamgrasp::robot
