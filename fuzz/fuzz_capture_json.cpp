// capture.json as untrusted input: any document either reads or is refused with InputError;
// anything else (another exception, a crash, a sanitizer report) is a finding. The referenced
// files are checked for presence against a folder holding one gray view and one laser frame.
#include <opencv2/imgcodecs.hpp>

#include "base/error.hpp"
#include "fuzz/fuzz_common.hpp"
#include "io/capture_io.hpp"

using namespace beamgrasp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  static const std::filesystem::path folder = [] {
    const auto f = fuzz::scratch() / "capture";
    std::filesystem::create_directories(f / "views");
    std::filesystem::create_directories(f / "laser");
    cv::imwrite((f / "views/00.png").string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(0)));
    cv::imwrite((f / "laser/000.png").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
    return f;
  }();
  const auto j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;  // not JSON: read_json_file refuses it before this point
  io::ReadOptions options;
  options.decode_images = (size & 1) == 0;  // both paths: presence only, and decoding the small images
  try {
    const Capture c = io::capture_from_json(j, folder, options);
    (void)c;
  } catch (const InputError&) {
  }
  return 0;
}
