#include "robot/aravis_camera.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "robot/serial/robot_error.hpp"

#ifdef BEAMGRASP_HAVE_ARAVIS
#include <arv.h>
#endif

namespace beamgrasp::robot {

AravisSettings aravis_settings(const std::string& device, const CameraModel& calibrated, const CameraFormat& format,
                               double frame_period_s) {
  AravisSettings a;
  a.device = device;
  a.width = calibrated.width;
  a.height = calibrated.height;
  a.pixel_format = format.pixel_format;
  a.exposure_us = format.exposure_us;
  a.frame_period_s = frame_period_s;
  return a;
}

#ifdef BEAMGRASP_HAVE_ARAVIS

namespace {

// Takes a GError's message (and frees it); empty when there was none.
std::string taken(GError*& err) {
  if (!err) return "";
  std::string m = err->message;
  g_clear_error(&err);
  return m;
}

cv::Mat to_mat(ArvBuffer* b, const std::string& what) {
  size_t size = 0;
  const auto* data = static_cast<const unsigned char*>(arv_buffer_get_image_data(b, &size));
  const int w = arv_buffer_get_image_width(b), h = arv_buffer_get_image_height(b);
  const ArvPixelFormat f = arv_buffer_get_image_pixel_format(b);
  const auto need = [&](size_t bpp) {
    if (!data || w <= 0 || h <= 0 || size < size_t(w) * size_t(h) * bpp)
      throw ConnectionError(what, "frame received", "a frame of " + std::to_string(size) + " bytes for " +
                                                        std::to_string(w) + " x " + std::to_string(h) + " pixels");
  };
  cv::Mat out;
  switch (f) {
    case ARV_PIXEL_FORMAT_MONO_8:
      need(1);
      return cv::Mat(h, w, CV_8UC1, const_cast<unsigned char*>(data)).clone();
    case ARV_PIXEL_FORMAT_RGB_8_PACKED:
      need(3);
      cv::cvtColor(cv::Mat(h, w, CV_8UC3, const_cast<unsigned char*>(data)), out, cv::COLOR_RGB2BGR);
      return out;
    case ARV_PIXEL_FORMAT_BGR_8_PACKED:
      need(3);
      return cv::Mat(h, w, CV_8UC3, const_cast<unsigned char*>(data)).clone();
    case ARV_PIXEL_FORMAT_BAYER_RG_8:
    case ARV_PIXEL_FORMAT_BAYER_BG_8:
    case ARV_PIXEL_FORMAT_BAYER_GR_8:
    case ARV_PIXEL_FORMAT_BAYER_GB_8: {
      need(1);
      // GenICam names the first two pixels of the first row; OpenCV names the second row's.
      const int code = f == ARV_PIXEL_FORMAT_BAYER_RG_8   ? cv::COLOR_BayerBG2BGR
                       : f == ARV_PIXEL_FORMAT_BAYER_BG_8 ? cv::COLOR_BayerRG2BGR
                       : f == ARV_PIXEL_FORMAT_BAYER_GR_8 ? cv::COLOR_BayerGB2BGR
                                                          : cv::COLOR_BayerGR2BGR;
      cv::cvtColor(cv::Mat(h, w, CV_8UC1, const_cast<unsigned char*>(data)), out, code);
      return out;
    }
    default:
      throw ConnectionError(what, "frame received", "pixel format 0x" + [&] {
        char b[16];
        std::snprintf(b, sizeof b, "%08x", unsigned(f));
        return std::string(b);
      }() + " is not one this reads (Mono8, RGB8, BGR8, Bayer 8-bit)");
  }
}

}  // namespace

struct AravisCamera::Device {
  ArvCamera* camera = nullptr;
  ArvStream* stream = nullptr;
  ~Device() {
    if (camera) {
      GError* err = nullptr;
      arv_camera_stop_acquisition(camera, &err);
      g_clear_error(&err);
    }
    if (stream) g_object_unref(stream);
    if (camera) g_object_unref(camera);
  }
};

AravisCamera::AravisCamera(const AravisSettings& s, std::function<double()> clock, std::function<bool()> laser_on)
    : settings_(s), clock_(std::move(clock)), laser_on_(std::move(laser_on)), device_(std::make_unique<Device>()) {
  const std::string what = "camera aravis:" + s.device;
  GError* err = nullptr;
  const auto check = [&](const std::string& step) {
    if (const std::string m = taken(err); !m.empty()) throw ConnectionError(what, "opening", step + ": " + m);
  };
  device_->camera = arv_camera_new(s.device.c_str(), &err);
  if (!device_->camera) {
    arv_update_device_list();
    std::string found;
    for (unsigned i = 0; i < arv_get_n_devices(); ++i) found += std::string(found.empty() ? "" : ", ") + arv_get_device_id(i);
    throw ConnectionError(what, "not opened",
                          "no such camera (" + taken(err) + "); found: " + (found.empty() ? "none" : found));
  }
  ArvCamera* cam = device_->camera;
  if (s.width > 0 && s.height > 0) {
    arv_camera_set_region(cam, 0, 0, s.width, s.height, &err);
    check("setting the region " + std::to_string(s.width) + " x " + std::to_string(s.height));
  }
  guint n = 0;
  const char** formats = arv_camera_dup_available_pixel_formats_as_strings(cam, &n, &err);
  std::vector<std::string> available;
  for (guint i = 0; formats && i < n; ++i) available.emplace_back(formats[i]);
  g_free(formats);
  g_clear_error(&err);
  std::string format = s.pixel_format;
  if (format == "auto") {
    format = "Mono8";
    for (const char* want : {"RGB8", "BGR8", "BayerRG8", "BayerBG8", "BayerGR8", "BayerGB8"})
      if (std::find(available.begin(), available.end(), want) != available.end()) {
        format = want;
        break;
      }
  }
  arv_camera_set_pixel_format_from_string(cam, format.c_str(), &err);
  if (err) {
    std::string list;
    for (const std::string& a : available) list += (list.empty() ? "" : ", ") + a;
    throw ConnectionError(what, "opening", "pixel format " + format + ": " + taken(err) + " (the camera has: " + list + ")");
  }
  format_ = format;
  if (s.exposure_us > 0) {
    arv_camera_set_exposure_time(cam, s.exposure_us, &err);
    check("exposure " + std::to_string(s.exposure_us) + " us");
  }
  arv_camera_set_trigger(cam, "Software", &err);
  check("software trigger");
  device_->stream = arv_camera_create_stream(cam, nullptr, nullptr, &err);
  check("the stream");
  if (!device_->stream) throw ConnectionError(what, "opening", "no stream");
  const guint payload = arv_camera_get_payload(cam, &err);
  check("the payload size");
  for (int i = 0; i < 4; ++i) arv_stream_push_buffer(device_->stream, arv_buffer_new(payload, nullptr));
  arv_camera_start_acquisition(cam, &err);
  check("starting the acquisition");
}

AravisCamera::~AravisCamera() = default;

Frame AravisCamera::grab() {
  const std::string what = "camera aravis:" + settings_.device + " frame " + std::to_string(frames_);
  Frame f;
  f.time_s = clock_() + settings_.frame_period_s / 2;
  GError* err = nullptr;
  arv_camera_software_trigger(device_->camera, &err);
  if (const std::string m = taken(err); !m.empty()) throw ConnectionError(what, "triggering", m);
  ArvBuffer* b = arv_stream_timeout_pop_buffer(device_->stream, guint64(settings_.timeout.count()) * 1000);
  if (!b) throw TimeoutError(what, "triggered", "no frame within " + std::to_string(settings_.timeout.count()) + " ms");
  try {
    if (arv_buffer_get_status(b) != ARV_BUFFER_STATUS_SUCCESS)
      throw ConnectionError(what, "frame received", "the frame arrived incomplete (status " +
                                                        std::to_string(int(arv_buffer_get_status(b))) + ")");
    f.image = to_mat(b, what);
  } catch (...) {
    arv_stream_push_buffer(device_->stream, b);
    throw;
  }
  arv_stream_push_buffer(device_->stream, b);
  const bool laser = laser_on_ && laser_on_();
  if (!laser && f.image.channels() == 3) cv::cvtColor(f.image, f.image, cv::COLOR_BGR2GRAY);
  if (laser && f.image.channels() == 1) cv::cvtColor(f.image, f.image, cv::COLOR_GRAY2BGR);
  ++frames_;
  return f;
}

bool aravis_available() { return true; }

#else

struct AravisCamera::Device {};

AravisCamera::AravisCamera(const AravisSettings& s, std::function<double()>, std::function<bool()>) : settings_(s) {
  throw InputError("--camera aravis:" + s.device, "this build has no Aravis (install libaravis-dev and build again)");
}
AravisCamera::~AravisCamera() = default;
Frame AravisCamera::grab() { return {}; }
bool aravis_available() { return false; }

#endif

}  // namespace beamgrasp::robot
