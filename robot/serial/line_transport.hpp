// A line-oriented byte transport for the controller link: a serial port (termios: baud, 8N1, raw,
// no RTS/CTS, which the CRS C500C did not honour) or either end of a pseudo-terminal.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace beamgrasp::robot {

// The longest line the link accepts (the protocol's longest reply is under 100 bytes).
inline constexpr size_t kMaxLineBytes = 512;

// `bytes` with everything but printable ASCII written as \xNN: what a controller sent may be
// echoed in messages and run.json without reaching the terminal as escape codes.
std::string printable(std::string_view bytes);

// True when `line` is valid UTF-8 without control characters (tab allowed).
bool is_text_line(std::string_view line);

class LineTransport {
 public:
  virtual ~LineTransport() = default;
  // Sends one line (a newline is appended). Throws ConnectionError when the link is gone.
  virtual void write_line(const std::string& line) = 0;
  // The next line without its newline, or nullopt when none arrived within `timeout`.
  // Throws ConnectionError when the link closed, ProtocolError (command "read") for a line that is
  // not text (is_text_line) or longer than kMaxLineBytes; the bad line is dropped.
  virtual std::optional<std::string> read_line(std::chrono::milliseconds timeout) = 0;
};

// Over a file descriptor (a serial device, a pty end or a socket), or a pair of them (a child
// process's stdout to read and its stdin to write); closes them on destruction when it owns them.
class FdTransport : public LineTransport {
 public:
  FdTransport(int fd, bool owns, std::string name);
  FdTransport(int read_fd, int write_fd, bool owns, std::string name);
  ~FdTransport() override;
  void write_line(const std::string& line) override;
  std::optional<std::string> read_line(std::chrono::milliseconds timeout) override;
  int fd() const { return fd_; }
  // The longest line read_line accepts (kMaxLineBytes unless set): a robot bridge's image replies
  // carry an inline PNG.
  void set_line_limit(size_t bytes) { max_line_ = bytes; }
  // Closes the write side only (a child process reads end of file on its stdin).
  void close_write();

 private:
  int fd_, write_fd_;
  bool owns_;
  std::string name_;
  std::string buffer_;
  size_t scanned_ = 0;  // bytes of buffer_ already searched for a line end
  size_t max_line_ = kMaxLineBytes;
};

// Opens a serial device raw at `baud` (9600 .. 115200), 8N1, no flow control, and discards
// whatever the device had buffered (stale bytes would fail the first command).
std::unique_ptr<FdTransport> open_serial(const std::string& device, int baud);

// Puts a terminal file descriptor (a serial port or a pty end) into raw 8N1 mode at `baud`.
void make_raw(int fd, int baud, const std::string& name);

}  // namespace beamgrasp::robot
