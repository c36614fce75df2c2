#include "io/output_folder.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <mutex>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>

#include "base/error.hpp"

namespace beamgrasp::io {

namespace fs = std::filesystem;

namespace {

// Inside every temporary folder while it is ours to remove: the cleanup of a later run removes a
// ".NAME.tmp-..." folder only when it finds this file in it.
constexpr const char* kMarker = ".beamgrasp-temporary";
// The file system's limit on one name (NAME_MAX on Linux file systems).
constexpr size_t kMaxName = 255;
// How much of the target's name its temporary repeats: room is left for ".tmp-PID-XXXXXX".
constexpr size_t kNameInTemporary = 200;

std::string why(int err) { return std::strerror(err); }

std::string temporary_prefix(const std::string& name) {
  return "." + name.substr(0, kNameInTemporary) + ".tmp-";
}

std::string temporary_template(const fs::path& target) {
  return (target.parent_path() / (temporary_prefix(target.filename().string()) + std::to_string(::getpid()) + "-XXXXXX"))
      .string();
}

mode_t default_mode(mode_t full) {
  static const mode_t mask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  return full & ~mask;
}

// The live temporaries and where each will land, for shown_path.
std::mutex registry_mutex;
std::vector<std::pair<std::string, std::string>> registry;

void register_temporary(const fs::path& tmp, const fs::path& target) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  registry.emplace_back(tmp.string(), target.string());
}

void unregister_temporary(const fs::path& tmp) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  std::erase_if(registry, [&](const auto& e) { return e.first == tmp.string(); });
}

fs::path canonical_or_normal(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : c;
}

// `inner` is `outer` or lies below it (both absolute and canonical).
bool lies_within_canonical(const fs::path& inner, const fs::path& outer) {
  auto o = outer.begin();
  auto i = inner.begin();
  for (; o != outer.end(); ++o, ++i)
    if (i == inner.end() || *i != *o) return false;
  return true;
}

fs::path normalised(const fs::path& target) {
  if (target.empty()) throw InputError("output path", "empty path");
  fs::path p = fs::absolute(target).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "dir/" and "." name the folder itself
  if (p == p.root_path()) throw InputError(target.string(), "cannot replace the root folder");
  for (const auto& part : p)
    if (part.string().size() > kMaxName)
      throw InputError(target.string(), "a name in this path is " + std::to_string(part.string().size()) +
                                            " bytes, longer than the file system allows (" + std::to_string(kMaxName) + ")");
  return p;
}

std::string kinds_text(const std::vector<std::string>& kinds) {
  std::string s;
  for (const auto& k : kinds) s += (s.empty() ? "" : " or ") + k;
  return s;
}

bool process_alive(long pid) { return pid > 0 && (::kill(pid_t(pid), 0) == 0 || errno == EPERM); }

// An output never replaces, or holds, what the command reads.
void refuse_inputs_inside(const fs::path& target, const std::vector<fs::path>& inputs) {
  const fs::path t = canonical_or_normal(target);
  std::error_code ec;
  for (const fs::path& input : inputs) {
    if (input.empty() || !fs::exists(fs::symlink_status(input, ec))) continue;  // a name, not a file (an object set's)
    if (lies_within_canonical(canonical_or_normal(input), t))
      throw InputError(target.string(), "holds this command's input " + input.string() +
                                            ": refusing to replace it (choose another output)");
  }
}

// The nearest existing folder above `p` must be a folder this process can write in.
void check_writable_parent(const fs::path& p) {
  fs::path dir = p.parent_path();
  std::error_code ec;
  while (!dir.empty() && !fs::exists(fs::symlink_status(dir, ec)) && dir != dir.root_path()) dir = dir.parent_path();
  if (dir.empty()) return;
  if (!fs::is_directory(dir, ec)) throw InputError(p.string(), "cannot be made: " + dir.string() + " is not a folder");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(p.string(), "cannot be written: " + dir.string() + ": " + why(errno));
}

void make_parent(const fs::path& target) {
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw InputError(target.string(), "cannot make its folder " + target.parent_path().string() + ": " + ec.message());
}

// Writes our marker into `folder`; false when that is not possible.
bool mark_ours(const fs::path& folder) {
  const int fd = ::open((folder / kMarker).c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  const std::string pid = std::to_string(::getpid()) + "\n";
  const bool ok = ::write(fd, pid.data(), pid.size()) == ssize_t(pid.size());
  ::close(fd);
  return ok;
}

void unmark(const fs::path& folder) { ::unlink((folder / kMarker).c_str()); }

bool holds_kind(const fs::path& p, const std::vector<std::string>& kinds) {
  std::error_code ec;
  if (fs::is_empty(p, ec) && !ec) return true;
  for (const auto& k : kinds)
    if (fs::exists(p / k, ec)) return true;
  return false;
}

}  // namespace

fs::path OutputFolder::check_target(const fs::path& target, const std::vector<std::string>& kinds,
                                    const std::vector<fs::path>& inputs) {
  const fs::path p = normalised(target);
  refuse_inputs_inside(p, inputs);
  std::error_code ec;
  const auto st = fs::symlink_status(p, ec);
  if (!fs::exists(st)) {
    check_writable_parent(p);
    return p;
  }
  if (fs::is_symlink(st)) throw InputError(p.string(), "is a symbolic link: refusing to replace it");
  if (!fs::is_directory(st)) throw InputError(p.string(), "exists and is not a folder: refusing to replace it");
  if (!holds_kind(p, kinds))
    throw InputError(p.string(), "exists and is not an output folder of this command (it holds no " +
                                     kinds_text(kinds) + "): refusing to replace it");
  check_writable_parent(p);
  return p;
}

OutputFolder::OutputFolder(const fs::path& target, std::vector<std::string> kinds, const std::vector<fs::path>& inputs)
    : kinds_(std::move(kinds)), target_(check_target(target, kinds_, inputs)) {
  make_parent(target_);
  remove_stale_temporaries(target_);
  std::string name = temporary_template(target_);
  if (!::mkdtemp(name.data()))
    throw InputError(target_.string(), "cannot create a folder in " + target_.parent_path().string() + ": " + why(errno));
  tmp_ = name;
  ::chmod(tmp_.c_str(), default_mode(0777));  // mkdtemp makes it 0700; the output gets the usual mode
  if (!mark_ours(tmp_)) {
    const int err = errno;
    std::error_code ec;
    fs::remove_all(tmp_, ec);
    throw InputError(target_.string(), "cannot write in " + target_.parent_path().string() + ": " + why(err));
  }
  register_temporary(tmp_, target_);
}

OutputFolder::~OutputFolder() {
  unregister_temporary(tmp_);
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void OutputFolder::commit() {
  std::error_code ec;
  const auto refuse = [&](const std::string& what) {
    throw InputError(target_.string(), what + " (this run's output is not kept)");
  };
  for (int attempt = 0; attempt < 8; ++attempt) {
    if (::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE) == 0) {
      unmark(target_);
      committed_ = true;
      return;
    }
    const int err = errno;
    if (err == EINVAL || err == ENOSYS) break;  // no renameat2 here: the two-rename fallback below
    if (err != EEXIST && err != ENOTEMPTY) refuse("cannot put the output in place: " + why(err));
    // The target exists (already, or another writer put it there since the checks): replace it only
    // when it is still ours to replace.
    const auto st = fs::symlink_status(target_, ec);
    if (!fs::is_directory(st) || fs::is_symlink(st) || !holds_kind(target_, kinds_))
      refuse("was replaced while this command ran by something that is not an output folder of this command");
    if (::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
      // tmp_ now holds the old folder: marked as ours first, so that a kill here leaves it to the cleanup.
      unmark(target_);
      mark_ours(tmp_);
      committed_ = true;
      fs::remove_all(tmp_, ec);
      return;
    }
    if (errno == ENOENT) continue;  // the other writer's folder went away: try the plain rename again
    if (errno == EINVAL || errno == ENOSYS) break;
    refuse("cannot put the output in place: " + why(errno));
  }
  // A file system without renameat2's flags: two renames, the old folder kept beside until then.
  if (fs::exists(fs::symlink_status(target_, ec))) {
    std::string old = temporary_template(target_);
    if (!::mkdtemp(old.data())) refuse("cannot put the output in place: " + why(errno));
    mark_ours(target_);
    if (::rename(target_.c_str(), old.c_str()) != 0) {
      unmark(target_);
      refuse("cannot move the old output aside: " + why(errno));
    }
    if (::rename(tmp_.c_str(), target_.c_str()) != 0) refuse("cannot put the output in place: " + why(errno));
    unmark(target_);
    committed_ = true;
    fs::remove_all(old, ec);
    return;
  }
  if (::rename(tmp_.c_str(), target_.c_str()) != 0) refuse("cannot put the output in place: " + why(errno));
  unmark(target_);
  committed_ = true;
}

bool lies_within(const fs::path& inner, const fs::path& outer) {
  return lies_within_canonical(canonical_or_normal(inner), canonical_or_normal(outer));
}

void remove_stale_temporaries(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = temporary_prefix(target.filename().string());
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(prefix, 0) != 0) continue;
    // Exactly PID-XXXXXX after the prefix, as mkdtemp and mkstemp make it.
    const std::string rest = f.substr(prefix.size());
    const size_t dash = rest.find('-');
    if (dash == 0 || dash == std::string::npos || rest.size() != dash + 7) continue;
    const std::string pid = rest.substr(0, dash);
    if (pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (process_alive(std::stol(pid))) continue;
    const auto st = fs::symlink_status(e.path(), ec);
    if (fs::is_directory(st)) {
      if (!fs::is_regular_file(fs::symlink_status(e.path() / kMarker, ec))) continue;  // not ours
      fs::remove_all(e.path(), ec);
    } else if (fs::is_regular_file(st)) {
      fs::remove(e.path(), ec);
    }
  }
}

void check_output_file(const fs::path& file, const std::vector<fs::path>& inputs) {
  if (file.empty()) throw InputError("output path", "empty path");
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(file.string(), "is a folder: an output file was expected here");
  // Only a regular file is replaced: never a link (/dev/stdout is one), a device or a FIFO.
  const auto st = fs::symlink_status(file, ec);
  if (fs::is_symlink(st)) throw InputError(file.string(), "is a symbolic link: refusing to replace it");
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw InputError(file.string(), "exists and is not a regular file: refusing to replace it");
  if (!file.has_filename()) throw InputError(file.string(), "names a folder: an output file was expected here");
  const fs::path p = normalised(file);
  for (const fs::path& input : inputs)
    if (!input.empty() && canonical_or_normal(input) == canonical_or_normal(p))
      throw InputError(file.string(), "is this command's input: refusing to overwrite it");
  check_writable_parent(p);
}

void write_file_atomically(const fs::path& file, const std::string& bytes) {
  const std::string shown = shown_path(file);
  if (file.empty()) throw InputError("output path", "empty path");
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(shown, "is a folder: an output file was expected here");
  const fs::path target = fs::absolute(file).lexically_normal();
  if (target.filename().string().size() > kMaxName)
    throw InputError(shown, "the name is longer than the file system allows (" + std::to_string(kMaxName) + " bytes)");
  make_parent(target);
  remove_stale_temporaries(target);
  std::string tmp = temporary_template(target);
  const int fd = ::mkstemp(tmp.data());  // O_CREAT | O_EXCL: never follows a planted link
  if (fd < 0) throw InputError(shown, "cannot create a file in " + shown_path(target.parent_path()) + ": " + why(errno));
  const auto fail = [&](const std::string& what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw InputError(shown, what + ": " + why(err));
  };
  ::fchmod(fd, default_mode(0666));
  for (size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot write", n < 0 ? errno : ENOSPC);
    done += size_t(n);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InputError(shown, "cannot write: " + why(err));
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InputError(shown, "cannot put the file in place: " + why(err));
  }
}

std::string shown_path(const fs::path& p) {
  const std::string s = p.string();
  std::lock_guard<std::mutex> lock(registry_mutex);
  for (const auto& [tmp, target] : registry)
    if (s.rfind(tmp, 0) == 0 && (s.size() == tmp.size() || s[tmp.size()] == '/')) return target + s.substr(tmp.size());
  return s;
}

}  // namespace beamgrasp::io
