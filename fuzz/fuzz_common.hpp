// What every fuzz target shares: a scratch folder of its own (per process, so parallel jobs do not
// collide) and the rule that the only acceptable failure is the documented one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace beamgrasp::fuzz {

// This process's own scratch folder, removed when the process exits (each run made one, and the
// temporary directory filled with them).
inline const std::filesystem::path& scratch() {
  struct Scratch {
    std::filesystem::path dir;
    Scratch() : dir(std::filesystem::temp_directory_path() / ("beamgrasp-fuzz-" + std::to_string(::getpid()))) {
      std::filesystem::create_directories(dir);
    }
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  static const Scratch s;
  return s.dir;
}

inline std::filesystem::path write_file(const std::string& name, const std::uint8_t* data, size_t size) {
  const auto p = scratch() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return p;
}

}  // namespace beamgrasp::fuzz
