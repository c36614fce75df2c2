// robot::VideoCamera, a camera through OpenCV's VideoCapture, which lives in the plugin
// (io/opencv_plugin.hpp): a video file stands in for the device.
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/videoio.hpp>

#include "base/error.hpp"
#include "io/opencv_plugin.hpp"
#include "robot/video_camera.hpp"

namespace fs = std::filesystem;
using namespace beamgrasp;

TEST(OpenCvPlugin, AVideoFileIsACameraThroughThePlugin) {
  const fs::path dir = fs::temp_directory_path() / "beamgrasp-video-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path video = dir / "frames.avi";
  {
    // OpenCV's own Motion-JPEG writer, which needs no FFmpeg.
    cv::VideoWriter w(video.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                      cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 3; ++i) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(40 * i, 100, 200)));
  }
  robot::VideoCamera camera(video.string(), 10);
  EXPECT_TRUE(io::opencv_plugin::loaded());
  for (int i = 0; i < 3; ++i) {
    const robot::Frame f = camera.grab();
    EXPECT_EQ(f.image.size(), cv::Size(64, 48));
    EXPECT_NEAR(cv::mean(f.image)[0], 40 * i, 6);  // blue, as written (JPEG is lossy)
  }
  EXPECT_THROW(camera.grab(), PipelineError);
  try {
    robot::VideoCamera missing((dir / "none.avi").string());
    ADD_FAILURE() << "a missing video opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.avi"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
