#include "io/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/error.hpp"

namespace beamgrasp::io {

namespace fs = std::filesystem;

namespace {

std::string referenced(const std::string& key) { return key.empty() ? "" : " (" + key + ")"; }

std::string article(const std::string& what) {
  return (!what.empty() && std::strchr("aeiouAEIOU", what[0]) ? "an " : "a ") + what;
}

// The refusal for a file of mode `mode` (from stat), or "" for a regular file.
std::string refusal(mode_t mode, const std::string& what) {
  if (S_ISREG(mode)) return {};
  if (S_ISDIR(mode)) return "is a folder, not " + article(what);
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a regular file: refusing to read it as " + article(what);
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, not a regular file: refusing to read it as " + article(what);
  if (S_ISSOCK(mode)) return "is a socket, not a regular file: refusing to read it as " + article(what);
  return "is not a regular file: refusing to read it as " + article(what);
}

}  // namespace

void require_regular_file(const fs::path& file, const std::string& what, const std::string& key) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) {
    if (errno == ENOENT) throw InputError(file.string(), "file does not exist" + referenced(key));
    throw InputError(file.string(), std::string("cannot read: ") + std::strerror(errno) + referenced(key));
  }
  if (const std::string r = refusal(st.st_mode, what); !r.empty()) throw InputError(file.string(), r + referenced(key));
}

std::string read_regular_file(const fs::path& file, const std::string& what, std::int64_t max_bytes) {
  require_regular_file(file, what);
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw InputError(file.string(), std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(file.string(), refusal(st.st_mode, what));
  }
  if (std::int64_t(st.st_size) > max_bytes) {
    ::close(fd);
    throw InputError(file.string(), "is " + std::to_string(st.st_size >> 20) + " MiB, over the limit of " +
                                        std::to_string(max_bytes >> 20) + " MiB for " + article(what));
  }
  std::string bytes;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw InputError(file.string(), std::string("cannot read: ") + std::strerror(err));
    }
    if (n == 0) break;
    bytes.append(buf, size_t(n));
    if (std::int64_t(bytes.size()) > max_bytes) {
      ::close(fd);
      throw InputError(file.string(), "grew past the limit of " + std::to_string(max_bytes >> 20) + " MiB while read");
    }
  }
  ::close(fd);
  return bytes;
}

}  // namespace beamgrasp::io
