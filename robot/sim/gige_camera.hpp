// The simulated workcell's camera behind GigE Vision (`run --robot sim --camera aravis:fake`): an
// in-process Aravis fake camera (ArvGvFakeCamera) on the loopback interface whose every software
// trigger renders one frame of the SimCamera, so the cycle models and picks from frames that
// crossed the GigE Vision stack (discovery, GVCP control, GVSP packets) through AravisCamera.
#pragma once

#include <memory>
#include <string>

#include "robot/sim/devices.hpp"

namespace beamgrasp::sim {

class GigECameraServer {
 public:
  // Serves `camera`'s renders as the device "Aravis-Fake-<serial>" on 127.0.0.1 (GVCP's port
  // 3956 there: one such server at a time on a machine). Throws InputError without Aravis,
  // ConnectionError when the loopback camera does not start.
  GigECameraServer(SimCamera& camera, const std::string& serial);
  ~GigECameraServer();
  GigECameraServer(const GigECameraServer&) = delete;
  GigECameraServer& operator=(const GigECameraServer&) = delete;

  std::string device() const;  // what AravisSettings::device takes: the camera's address, 127.0.0.1
  std::string name() const;    // its Aravis device id, "Aravis-Fake-<serial>"
  int frames_served() const;

 private:
  struct Server;
  std::unique_ptr<Server> s_;
};

}  // namespace beamgrasp::sim
