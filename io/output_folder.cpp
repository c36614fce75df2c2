#include "io/output_folder.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <unistd.h>

#include "engine/errors.hpp"

namespace beamgrasp::io {

namespace fs = std::filesystem;

namespace {

fs::path normalised(const fs::path& target) {
  if (target.empty()) throw InputError("--out", "empty path");
  fs::path p = fs::absolute(target).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "dir/" and "." name the folder itself
  if (p == p.root_path()) throw InputError(target.string(), "cannot replace the root folder");
  return p;
}

std::string kinds_text(const std::vector<std::string>& kinds) {
  std::string s;
  for (const auto& k : kinds) s += (s.empty() ? "" : " or ") + k;
  return s;
}

bool process_alive(long pid) { return pid > 0 && (::kill(pid_t(pid), 0) == 0 || errno == EPERM); }

}  // namespace

fs::path OutputFolder::check_target(const fs::path& target, const std::vector<std::string>& kinds) {
  const fs::path p = normalised(target);
  std::error_code ec;
  const auto st = fs::symlink_status(p, ec);
  if (!fs::exists(st)) return p;
  if (fs::is_symlink(st)) throw InputError(p.string(), "is a symbolic link: refusing to replace it");
  if (!fs::is_directory(st)) throw InputError(p.string(), "exists and is not a folder: refusing to replace it");
  if (fs::is_empty(p, ec)) return p;
  for (const auto& k : kinds)
    if (fs::exists(p / k)) return p;
  throw InputError(p.string(), "exists and is not an output folder of this command (it holds no " + kinds_text(kinds) +
                                   "): refusing to replace it");
}

OutputFolder::OutputFolder(const fs::path& target, std::vector<std::string> kinds)
    : target_(check_target(target, kinds)) {
  fs::create_directories(target_.parent_path());
  remove_stale_temporaries(target_);
  tmp_ = target_.parent_path() / ("." + target_.filename().string() + ".tmp-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(tmp_, ec);
  fs::create_directory(tmp_);
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void OutputFolder::commit() {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target_, ec))) {
    fs::rename(tmp_, target_);
  } else if (::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    // tmp_ now holds the old folder.
    fs::remove_all(tmp_, ec);
  } else {
    // A file system without the exchange: two renames, with the old folder kept beside until then.
    const fs::path old = target_.parent_path() / ("." + target_.filename().string() + ".old-" + std::to_string(::getpid()));
    fs::remove_all(old, ec);
    fs::rename(target_, old);
    fs::rename(tmp_, target_);
    fs::remove_all(old, ec);
  }
  committed_ = true;
}

void remove_stale_temporaries(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string name = target.filename().string();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    for (const std::string& prefix : {"." + name + ".tmp-", "." + name + ".old-", name + ".tmp-", name + ".old-"}) {
      if (f.rfind(prefix, 0) != 0) continue;
      const std::string pid = f.substr(prefix.size());
      if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      if (!process_alive(std::stol(pid))) fs::remove_all(e.path(), ec);
    }
  }
}

void check_output_file(const fs::path& file) {
  if (file.empty()) throw InputError("--out", "empty path");
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(file.string(), "is a folder: an output file was expected here");
  if (!file.has_filename()) throw InputError(file.string(), "names a folder: an output file was expected here");
}

}  // namespace beamgrasp::io
