// Bundled captures decoded once per process, shared by the benchmarks.
#pragma once

#include <map>
#include <string>

#include "engine/core/capture.hpp"
#include "io/capture_io.hpp"

namespace beamgrasp::bench {

inline const Capture& bundled(const std::string& name) {
  static std::map<std::string, Capture> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, io::read_capture(std::string(BEAMGRASP_SOURCE_DIR) + "/datasets/" + name)).first;
  return it->second;
}

}  // namespace beamgrasp::bench
