#include "robot/video_camera.hpp"

#include <cctype>

#include "base/error.hpp"

namespace beamgrasp::robot {

VideoCamera::VideoCamera(const std::string& source, double fps) : source_(source), fps_(fps) {
  const bool index = !source.empty() && std::all_of(source.begin(), source.end(), [](unsigned char c) { return std::isdigit(c); });
  const bool ok = index ? capture_.open(std::stoi(source)) : capture_.open(source);
  if (!ok || !capture_.isOpened()) throw InputError("camera " + source, "cannot be opened by OpenCV's VideoCapture");
}

Frame VideoCamera::grab() {
  Frame f;
  if (!capture_.read(f.image) || f.image.empty()) throw PipelineError("camera " + source_ + ": no frame");
  f.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return f;
}

}  // namespace beamgrasp::robot
