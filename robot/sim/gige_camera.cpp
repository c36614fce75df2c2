#include "robot/sim/gige_camera.hpp"

#include <atomic>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "robot/serial/robot_error.hpp"

#ifdef BEAMGRASP_HAVE_ARAVIS
#include <arv.h>
#endif

namespace beamgrasp::sim {

#ifdef BEAMGRASP_HAVE_ARAVIS

struct GigECameraServer::Server {
  Server(SimCamera& c, std::string s) : camera(c), serial(std::move(s)) {}
  SimCamera& camera;
  std::string serial;
  ArvGvFakeCamera* fake = nullptr;
  std::atomic<int> served{0};

  // Aravis's fill callback, on the fake camera's thread while the cycle waits for the frame: the
  // render, in the pixel format and region the client set (gray replicated for colour formats).
  static void fill(ArvBuffer* buffer, void* data, guint32, guint32, ArvPixelFormat format) {
    auto* self = static_cast<Server*>(data);
    size_t size = 0;
    // The fake camera hands its own buffer to fill, as const as the reading API declares it.
    auto* out = static_cast<unsigned char*>(const_cast<void*>(arv_buffer_get_data(buffer, &size)));
    const int w = arv_buffer_get_image_width(buffer), h = arv_buffer_get_image_height(buffer);
    const robot::Frame f = self->camera.grab();
    cv::Mat img;
    int channels = 1;
    if (format == ARV_PIXEL_FORMAT_RGB_8_PACKED || format == ARV_PIXEL_FORMAT_BGR_8_PACKED) {
      channels = 3;
      if (f.image.channels() == 1) cv::cvtColor(f.image, img, cv::COLOR_GRAY2BGR);
      else img = f.image;
      if (format == ARV_PIXEL_FORMAT_RGB_8_PACKED) cv::cvtColor(img, img, cv::COLOR_BGR2RGB);
    } else {
      if (f.image.channels() == 3) cv::cvtColor(f.image, img, cv::COLOR_BGR2GRAY);
      else img = f.image;
    }
    cv::Mat target(h, w, CV_8UC(channels), out);
    target.setTo(0);
    const cv::Rect r(0, 0, std::min(w, img.cols), std::min(h, img.rows));
    img(r).copyTo(target(r));
    ++self->served;
  }
};

GigECameraServer::GigECameraServer(SimCamera& camera, const std::string& serial)
    : s_(std::make_unique<Server>(camera, serial)) {
  s_->fake = arv_gv_fake_camera_new("127.0.0.1", serial.c_str());
  if (!s_->fake || !arv_gv_fake_camera_is_running(s_->fake)) {
    if (s_->fake) g_object_unref(s_->fake);
    throw robot::ConnectionError("camera aravis:fake", "not started", "the fake GigE camera did not start on 127.0.0.1");
  }
  arv_fake_camera_set_fill_pattern(arv_gv_fake_camera_get_fake_camera(s_->fake), &Server::fill, s_.get());
}

GigECameraServer::~GigECameraServer() { g_object_unref(s_->fake); }

// By its address: opened by its name, Aravis may take the route through another interface (the
// discovery answer arrives on every one) and have the frames sent where the camera cannot reach.
std::string GigECameraServer::device() const { return "127.0.0.1"; }
std::string GigECameraServer::name() const { return "Aravis-Fake-" + s_->serial; }
int GigECameraServer::frames_served() const { return s_->served; }

#else

struct GigECameraServer::Server {};
GigECameraServer::GigECameraServer(SimCamera&, const std::string&) {
  throw InputError("--camera aravis:fake", "this build has no Aravis (install libaravis-dev and build again)");
}
GigECameraServer::~GigECameraServer() = default;
std::string GigECameraServer::device() const { return ""; }
std::string GigECameraServer::name() const { return ""; }
int GigECameraServer::frames_served() const { return 0; }

#endif

}  // namespace beamgrasp::sim
