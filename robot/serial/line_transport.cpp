#include "robot/serial/line_transport.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include "robot/serial/robot_error.hpp"

namespace beamgrasp::robot {

namespace {
speed_t baud_constant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    default: return 0;
  }
}
}  // namespace

std::string printable(std::string_view bytes) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += char(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

bool is_text_line(std::string_view s) {
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t') || c == 0x7f) return false;
      ++i;
      continue;
    }
    // Continuation bytes after a lead byte; 0xc0, 0xc1 and 0xf5.. never start a UTF-8 sequence.
    const int more = (c >= 0xc2 && c <= 0xdf) ? 1 : (c >= 0xe0 && c <= 0xef) ? 2 : (c >= 0xf0 && c <= 0xf4) ? 3 : -1;
    if (more < 0 || i + size_t(more) >= s.size()) return false;
    unsigned cp = c & (more == 1 ? 0x1fu : more == 2 ? 0x0fu : 0x07u);
    for (int k = 1; k <= more; ++k) {
      const unsigned char d = static_cast<unsigned char>(s[i + size_t(k)]);
      if ((d & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3fu);
    }
    // Overlong forms, surrogates and code points past U+10FFFF are not UTF-8.
    if ((more == 2 && cp < 0x800) || (more == 3 && (cp < 0x10000 || cp > 0x10ffff)) || (cp >= 0xd800 && cp <= 0xdfff))
      return false;
    i += size_t(more) + 1;
  }
  return true;
}

void make_raw(int fd, int baud, const std::string& name) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) throw ConnectionError("open " + name, "closed", std::strerror(errno));
  cfmakeraw(&t);
  t.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);  // 8N1, no RTS/CTS
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  const speed_t s = baud_constant(baud);
  if (!s) throw ConnectionError("open " + name, "closed", "unsupported baud rate " + std::to_string(baud));
  cfsetispeed(&t, s);
  cfsetospeed(&t, s);
  if (tcsetattr(fd, TCSANOW, &t) != 0) throw ConnectionError("open " + name, "closed", std::strerror(errno));
}

std::unique_ptr<FdTransport> open_serial(const std::string& device, int baud) {
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw ConnectionError("open " + device, "closed", std::strerror(errno));
  try {
    make_raw(fd, baud, device);
    ::tcflush(fd, TCIFLUSH);
  } catch (...) {
    ::close(fd);
    throw;
  }
  return std::make_unique<FdTransport>(fd, true, device);
}

FdTransport::FdTransport(int fd, bool owns, std::string name) : FdTransport(fd, fd, owns, std::move(name)) {}

FdTransport::FdTransport(int read_fd, int write_fd, bool owns, std::string name)
    : fd_(read_fd), write_fd_(write_fd), owns_(owns), name_(std::move(name)) {}

FdTransport::~FdTransport() {
  if (!owns_) return;
  if (write_fd_ >= 0 && write_fd_ != fd_) ::close(write_fd_);
  if (fd_ >= 0) ::close(fd_);
}

void FdTransport::close_write() {
  if (write_fd_ < 0 || write_fd_ == fd_) return;
  if (owns_) ::close(write_fd_);
  write_fd_ = -1;
}

void FdTransport::write_line(const std::string& line) {
  const std::string out = line + "\n";
  size_t done = 0;
  if (write_fd_ < 0) throw ConnectionError(line, "unknown", name_ + ": the link is closed for writing");
  while (done < out.size()) {
    const ssize_t n = ::write(write_fd_, out.data() + done, out.size() - done);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw ConnectionError(line, "unknown", name_ + ": write failed: " + std::strerror(errno));
    }
    done += size_t(n);
  }
}

std::optional<std::string> FdTransport::read_line(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    // Only the bytes not yet searched: a long line (an inline image) arrives in many reads.
    const auto nl = buffer_.find('\n', scanned_);
    scanned_ = nl == std::string::npos ? buffer_.size() : 0;
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.size() > max_line_)
        throw ProtocolError("read", "unknown", name_ + ": a line of " + std::to_string(line.size()) +
                                                   " bytes, over the limit of " + std::to_string(max_line_));
      if (!is_text_line(line))
        throw ProtocolError("read", "unknown", name_ + ": a line that is not UTF-8 text: '" + printable(line) + "'");
      return line;
    }
    if (buffer_.size() > max_line_) {
      const size_t n = buffer_.size();
      buffer_.clear();
      scanned_ = 0;
      throw ProtocolError("read", "unknown", name_ + ": " + std::to_string(n) + " bytes without a line end, over the limit of " +
                                                 std::to_string(max_line_));
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, int(left.count()));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw ConnectionError("read", "unknown", name_ + ": poll failed: " + std::strerror(errno));
    if (r == 0) return std::nullopt;
    char buf[65536];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n > 0) {
      buffer_.append(buf, size_t(n));
      continue;
    }
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    // 0 bytes after POLLIN, POLLHUP, or EIO (a pty whose other end closed): the link is gone.
    throw ConnectionError("read", "unknown", name_ + ": the other end closed the link");
  }
}

}  // namespace beamgrasp::robot
