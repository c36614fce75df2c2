// The gripper file and the calibration file as untrusted input: the first byte picks the reader,
// the rest is the document. Only InputError may come out.
#include "base/error.hpp"
#include "fuzz/fuzz_common.hpp"
#include "io/grasp_io.hpp"
#include "robot/rig_calibration.hpp"

using namespace beamgrasp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const auto j = nlohmann::json::parse(data + 1, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    if (data[0] & 1) {
      const robot::Calibration c = robot::calibration_from_json(j, "calibration.json");
      (void)c;
    } else {
      const Gripper g = io::gripper_from_json(j, "gripper.json");
      (void)g;
    }
  } catch (const InputError&) {
  }
  return 0;
}
