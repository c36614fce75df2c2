// The RAPL line protocol from both ends. Controller side: every input line goes through the
// emulator's parser, which must answer one line of text. Host side: the lines are the controller's
// replies to a fixed series of driver commands, which must end in a value or a RobotError; the
// confirmed stop must give up at its deadline without throwing.
#include <deque>

#include "fuzz/fuzz_common.hpp"
#include "robot/serial/rapl.hpp"

using namespace beamgrasp::robot;

namespace {

// Replays the input as the controller's lines; silence (a timeout) once they run out.
class ScriptedLink : public LineTransport {
 public:
  explicit ScriptedLink(std::deque<std::string> lines) : lines_(std::move(lines)) {}
  void write_line(const std::string&) override {}
  std::optional<std::string> read_line(std::chrono::milliseconds) override {
    if (lines_.empty()) return std::nullopt;
    std::string l = std::move(lines_.front());
    lines_.pop_front();
    if (l.size() > kMaxLineBytes) throw ProtocolError("read", "unknown", "over-long line");
    if (!is_text_line(l)) throw ProtocolError("read", "unknown", "not text: " + printable(l));
    return l;
  }

 private:
  std::deque<std::string> lines_;
};

class SilentLink : public LineTransport {
 public:
  void write_line(const std::string&) override {}
  std::optional<std::string> read_line(std::chrono::milliseconds) override { return std::nullopt; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  std::deque<std::string> lines;
  std::string cur;
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += char(data[i]);
    }
  }
  lines.push_back(cur);

  static RaplEmulator controller(std::make_unique<SilentLink>(), {});
  for (const auto& l : lines) {
    const std::string reply = controller.answer(l);
    if (!is_text_line(reply) || reply.find('\n') != std::string::npos) __builtin_trap();
  }
  if (controller.moving()) controller.answer("1 ABORT");

  RaplDriver::Options o;
  o.reply_timeout = std::chrono::milliseconds(1);
  o.motion_timeout = std::chrono::milliseconds(1);
  o.poll = std::chrono::milliseconds(0);
  o.stop_deadline = std::chrono::milliseconds(2);
  o.stop_retry = std::chrono::milliseconds(1);
  RaplDriver driver(std::make_unique<ScriptedLink>(lines), o);
  auto attempt = [](auto&& f) {
    try {
      f();
    } catch (const RobotError& e) {
      for (unsigned char c : std::string(e.what()))
        if (c < 0x20 || c >= 0x7f) __builtin_trap();  // controller bytes must arrive escaped
    }
  };
  double grip = 0;
  attempt([&] { driver.where(&grip); });
  attempt([&] { driver.move({400, 0, 100, 180, 0, 0}); });
  attempt([&] { (void)driver.moving(); });
  attempt([&] { driver.grip(20); });
  attempt([&] { driver.set_speed(50); });
  (void)driver.stop_confirmed();
  return 0;
}
