// A GenICam camera through Aravis (GigE Vision or USB3 Vision): `--camera aravis:NAME`. Frames are
// taken one per software trigger (an industrial camera's usual mode: the frame is exposed when
// asked for, not whenever the free-running sensor had one), in the pixel format asked for, and
// turned into what the cycle expects: 8-bit gray with the laser off, BGR with it on.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "engine/core/camera.hpp"
#include "robot/interfaces.hpp"

namespace beamgrasp::robot {

struct AravisSettings {
  std::string device;                    // Aravis's device id, e.g. "Basler-21234567" (arv-tool-0.8 lists them)
  std::string pixel_format = "auto";     // a GenICam name (Mono8, RGB8, BayerRG8, ...); auto: RGB8, else a Bayer, else Mono8
  double exposure_us = 0;                // 0: as the camera is set
  int width = 0, height = 0;             // the region from the sensor's corner; 0: as the camera is set
  double frame_period_s = 1.0 / 30.0;    // the cycle's spacing of sweep frames
  std::chrono::milliseconds timeout{3000};  // for each frame after its trigger
};

class AravisCamera : public Camera {
 public:
  // `clock`: the robot's clock (a frame's time is its value at the trigger plus half a period);
  // `laser_on`: whether the frame being taken is a laser frame. Throws ConnectionError naming the
  // device when it cannot be opened or set as asked (the message lists the pixel formats it has).
  AravisCamera(const AravisSettings& settings, std::function<double()> clock, std::function<bool()> laser_on);
  ~AravisCamera() override;
  AravisCamera(const AravisCamera&) = delete;
  AravisCamera& operator=(const AravisCamera&) = delete;

  // Throws TimeoutError when no frame comes within the timeout, ConnectionError when the frame
  // arrived broken (the buffer's status) or in a format this cannot read.
  Frame grab() override;
  double frame_period_s() const override { return settings_.frame_period_s; }
  const std::string& pixel_format() const { return format_; }
  int frames() const { return frames_; }

 private:
  struct Device;
  AravisSettings settings_;
  std::function<double()> clock_;
  std::function<bool()> laser_on_;
  std::unique_ptr<Device> device_;
  std::string format_;
  int frames_ = 0;
};

// What the program's --pixel-format and --exposure-us ask of an Aravis camera.
struct CameraFormat {
  std::string pixel_format = "auto";
  double exposure_us = 0;
};
// The settings for `device` at the calibrated camera's size, in `format`.
AravisSettings aravis_settings(const std::string& device, const CameraModel& calibrated, const CameraFormat& format,
                               double frame_period_s);

// Whether this build has Aravis (Debian's libaravis-dev); without it AravisCamera throws InputError.
bool aravis_available();

}  // namespace beamgrasp::robot
