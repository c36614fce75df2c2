// A test process's own folder under the temporary directory, removed when the process exits, so
// that runs of the suite do not pile folders up in /tmp (each name carries the process id, so two
// suites running side by side never share one).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace beamgrasp::test_support {

class ScratchRoot {
 public:
  explicit ScratchRoot(const std::string& prefix)
      : dir_(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()))) {}
  ScratchRoot(const ScratchRoot&) = delete;
  ScratchRoot& operator=(const ScratchRoot&) = delete;
  ~ScratchRoot() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  const std::filesystem::path& dir() const { return dir_; }

  // An empty folder `name` under the root (emptied if an earlier test left it).
  std::filesystem::path fresh(const std::string& name) const {
    const std::filesystem::path d = dir_ / name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace beamgrasp::test_support
