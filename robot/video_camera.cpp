#include "robot/video_camera.hpp"

#include "base/error.hpp"

namespace beamgrasp::robot {

VideoCamera::VideoCamera(const std::string& source, double fps)
    : capture_(std::make_unique<io::opencv_plugin::VideoSource>(source)), source_(source), fps_(fps) {}

Frame VideoCamera::grab() {
  Frame f;
  if (!capture_->read(f.image) || f.image.empty()) throw PipelineError("camera " + source_ + ": no frame");
  f.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return f;
}

}  // namespace beamgrasp::robot
