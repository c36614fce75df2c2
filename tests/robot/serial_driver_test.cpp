// The real driver against the controller emulator on a pseudo-terminal, with injected faults:
// each ends in a stopped arm and a typed error naming the command, never an unacknowledged motion.
#include <gtest/gtest.h>

#include <atomic>
#include <fcntl.h>
#include <pty.h>
#include <thread>
#include <unistd.h>

#include "robot/serial/rapl.hpp"

using namespace beamgrasp::robot;
using namespace std::chrono_literals;

namespace {

struct Link {
  std::unique_ptr<RaplEmulator> controller;
  std::unique_ptr<RaplDriver> driver;
  explicit Link(RaplEmulator::Options e = {}) {
    int master = -1, slave = -1;
    if (openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    make_raw(slave, 115200, "pty");
    make_raw(master, 115200, "pty master");
    controller = std::make_unique<RaplEmulator>(std::make_unique<FdTransport>(master, true, "pty master"), e);
    driver = std::make_unique<RaplDriver>(std::make_unique<FdTransport>(slave, true, "pty"), RaplDriver::Options{});
  }
};

RaplEmulator::Options with_fault(RaplEmulator::Fault f, const std::string& verb = "MOVE") {
  RaplEmulator::Options o;
  o.fault = f;
  o.fault_verb = verb;
  return o;
}

// Waits briefly for the emulated arm to come to rest (a stop is immediate; this absorbs scheduling).
bool comes_to_rest(const RaplEmulator& c) {
  for (int i = 0; i < 50 && c.moving(); ++i) std::this_thread::sleep_for(10ms);
  return !c.moving();
}

}  // namespace

TEST(RaplDriver, MovesGripsAndReportsWhere) {
  Link link;
  link.driver->set_speed(100);
  link.driver->move({420, 10, 250, 180, 0, 90});
  link.driver->wait_finished();
  double grip = 0;
  const Pose6 p = link.driver->where(&grip);
  EXPECT_NEAR(p[0], 420, 1e-6);
  EXPECT_NEAR(p[2], 250, 1e-6);
  EXPECT_NEAR(p[5], 90, 1e-6);
  link.driver->grip(30.5);
  EXPECT_NEAR(link.controller->grip(), 30.5, 1e-6);
  link.driver->move_straight({420, 10, 200, 180, 0, 90});
  link.driver->wait_finished();
  EXPECT_NEAR(link.controller->pose()[2], 200, 1e-6);
}

TEST(RaplDriver, ControllerErrorIsAMotionErrorAndTheArmStops) {
  Link link(with_fault(RaplEmulator::Fault::ErrorReply));
  try {
    link.driver->move({400, 0, 100, 180, 0, 0});
    FAIL() << "expected a MotionError";
  } catch (const MotionError& e) {
    EXPECT_EQ(e.command().rfind("MOVE", 0), 0u);
    EXPECT_NE(std::string(e.what()).find("servo error"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(comes_to_rest(*link.controller));
}

TEST(RaplDriver, NoReplyTimesOutAndAborts) {
  Link link(with_fault(RaplEmulator::Fault::NoReply));
  EXPECT_THROW(link.driver->move({400, 0, 100, 180, 0, 0}), TimeoutError);
  EXPECT_TRUE(comes_to_rest(*link.controller)) << "the driver must abort an unacknowledged motion";
}

TEST(RaplDriver, GarbledReplyIsAProtocolErrorAndAborts) {
  Link link(with_fault(RaplEmulator::Fault::Garbled));
  try {
    link.driver->move({400, 0, 100, 180, 0, 0});
    FAIL() << "expected a ProtocolError";
  } catch (const ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(comes_to_rest(*link.controller));
}

TEST(RaplDriver, DisconnectMidMoveIsAConnectionErrorAndTheArmStops) {
  Link link(with_fault(RaplEmulator::Fault::DisconnectAfterAck));
  link.driver->set_speed(5);
  // The controller acknowledges, then the cable goes: the ack itself may be lost with the link.
  try {
    link.driver->move({400, 0, 50, 180, 0, 0});
    link.driver->wait_finished();
    FAIL() << "expected a ConnectionError";
  } catch (const ConnectionError& e) {
    EXPECT_TRUE(e.command().rfind("MOVE", 0) == 0 || e.command() == "FINISH") << e.what();
  }
  EXPECT_FALSE(link.controller->moving());
  EXPECT_TRUE(link.controller->halted());
}

TEST(RaplDriver, SilentHostMakesTheControllerStopTheArm) {
  Link link;
  link.driver->set_speed(2);
  link.driver->move({400, 0, 20, 180, 0, 0});
  EXPECT_TRUE(link.controller->moving());
  std::this_thread::sleep_for(1500ms);  // the host falls silent for longer than the heartbeat (1 s)
  EXPECT_FALSE(link.controller->moving());
  EXPECT_TRUE(link.controller->halted());
  EXPECT_THROW(link.driver->move({400, 0, 100, 180, 0, 0}), MotionError);  // ERR HALT
  link.driver->abort();
  link.driver->move({400, 0, 290, 180, 0, 0});
  link.driver->wait_finished();
}

TEST(RaplDriver, OutOfRangeCommandsAreRefusedWithoutMotion) {
  Link link;
  EXPECT_THROW(link.driver->grip(75), MotionError);
  EXPECT_THROW(link.driver->move({400, 0, -5, 180, 0, 0}), MotionError);
  EXPECT_FALSE(link.controller->moving());
}

// ---- the confirmed safe stop, and bytes that are not protocol text ----

namespace {

// The controller's end as a raw pty the test writes to itself: a dead, frozen or babbling controller.
struct RawController {
  int master = -1;
  std::unique_ptr<RaplDriver> driver;
  explicit RawController(RaplDriver::Options o = {}) {
    int slave = -1;
    if (openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    make_raw(slave, 115200, "pty");
    make_raw(master, 115200, "pty master");
    driver = std::make_unique<RaplDriver>(std::make_unique<FdTransport>(slave, true, "pty"), o);
  }
  ~RawController() { ::close(master); }
  void send(const std::string& bytes) const { ASSERT_EQ(::write(master, bytes.data(), bytes.size()), ssize_t(bytes.size())); }
};

RaplDriver::Options quick_stop() {
  RaplDriver::Options o;
  o.reply_timeout = 300ms;
  o.stop_deadline = 600ms;
  o.stop_retry = 100ms;
  return o;
}

bool only_printable(const std::string& s) {
  for (unsigned char c : s)
    if (c < 0x20 || c >= 0x7f) return false;
  return true;
}

}  // namespace

TEST(RaplSafeStop, AWorkingControllerConfirmsTheStopMidMove) {
  Link link;
  link.driver->set_speed(10);
  link.driver->move({400, 0, 100, 180, 0, 0});
  ASSERT_TRUE(link.controller->moving());
  EXPECT_TRUE(link.driver->stop_confirmed());
  EXPECT_FALSE(link.controller->moving());
  EXPECT_EQ(link.driver->last_state(), "stopped (confirmed)");
}

TEST(RaplSafeStop, AControllerThatDropsTheFirstAbortIsAskedAgain) {
  // The controller ignores ABORT once (NoReply on that verb hits every ABORT, so use a raw end that
  // answers only the second one).
  RawController c(quick_stop());
  std::thread answer([&] {
    char buf[256];
    int aborts = 0;
    std::string acc;
    const auto until = std::chrono::steady_clock::now() + 2s;
    while (std::chrono::steady_clock::now() < until) {
      const ssize_t n = ::read(c.master, buf, sizeof buf);
      if (n <= 0) {
        std::this_thread::sleep_for(5ms);
        continue;
      }
      acc.append(buf, size_t(n));
      for (size_t nl; (nl = acc.find('\n')) != std::string::npos; acc.erase(0, nl + 1)) {
        const std::string line = acc.substr(0, nl);
        const std::string seq = line.substr(0, line.find(' '));
        if (line.find("ABORT") != std::string::npos && ++aborts == 2) c.send(seq + " OK\n");
        if (line.find("FINISH") != std::string::npos) {
          c.send(seq + " OK DONE\n");
          return;
        }
      }
    }
  });
  EXPECT_TRUE(c.driver->stop_confirmed());
  answer.join();
}

TEST(RaplSafeStop, AFrozenControllerIsNotConfirmedWithinTheDeadline) {
  RawController c(quick_stop());
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(c.driver->stop_confirmed());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(s, 0.5);
  EXPECT_LT(s, 2.0) << "the stop must give up at its deadline";
  EXPECT_EQ(c.driver->last_state(), "stop NOT confirmed");
}

TEST(RaplSafeStop, ABabblingControllerIsNotConfirmed) {
  RawController c(quick_stop());
  std::atomic<bool> done{false};
  std::thread babble([&] {
    while (!done) {
      c.send("\x1b[2J garbage \xff\xfe\n7 OK DONE\n99999 OK\n");
      std::this_thread::sleep_for(20ms);
    }
  });
  EXPECT_FALSE(c.driver->stop_confirmed());
  done = true;
  babble.join();
}

TEST(RaplSafeStop, ADeadLinkIsNotConfirmed) {
  RawController c(quick_stop());
  ::close(c.master);
  c.master = ::open("/dev/null", O_RDONLY);  // the destructor closes this instead
  EXPECT_FALSE(c.driver->stop_confirmed());
}

TEST(RaplLine, BytesThatAreNotUtf8AreAProtocolErrorWithTheBytesEscaped) {
  RawController c(quick_stop());
  std::thread reply([&] {
    std::this_thread::sleep_for(50ms);
    c.send("1 OK \x1b]0;owned\x07\xc3\x28\n");
  });
  try {
    c.driver->set_speed(50);
    FAIL() << "expected a ProtocolError";
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.command(), "SPEED 50");
    EXPECT_TRUE(only_printable(e.what())) << e.what();
    EXPECT_NE(std::string(e.what()).find("\\x1b"), std::string::npos) << e.what();
  }
  reply.join();
}

TEST(RaplLine, AnOverLongLineIsAProtocolError) {
  RawController c(quick_stop());
  std::thread reply([&] {
    std::this_thread::sleep_for(50ms);
    c.send("1 OK " + std::string(4000, 'x'));
  });
  try {
    c.driver->set_speed(50);
    FAIL() << "expected a ProtocolError";
  } catch (const ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("over the limit"), std::string::npos) << e.what();
  }
  reply.join();
}

TEST(RaplLine, TextChecksFollowUtf8) {
  EXPECT_TRUE(is_text_line("12 OK 400 0 300 180 0 0 60"));
  EXPECT_TRUE(is_text_line("1 ERR REACH \xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80"));  // é € 😀
  EXPECT_FALSE(is_text_line("\xc3\x28"));          // a lead byte without its continuation
  EXPECT_FALSE(is_text_line("\xc0\xaf"));          // an overlong '/'
  EXPECT_FALSE(is_text_line("\xed\xa0\x80"));      // a surrogate
  EXPECT_FALSE(is_text_line("\xf4\x90\x80\x80"));  // past U+10FFFF
  EXPECT_FALSE(is_text_line("a\x1b[31m"));         // a terminal escape
  EXPECT_FALSE(is_text_line("\xe2\x82"));          // cut short
  EXPECT_EQ(printable("a\x1b\xff\\"), "a\\x1b\\xff\\x5c");
}

TEST(RaplLine, OpeningASerialDeviceDiscardsStaleBytes) {
  int master = -1, slave = -1;
  ASSERT_EQ(openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  make_raw(master, 115200, "pty master");
  make_raw(slave, 115200, "pty");
  const std::string stale = "3 OK DONE\n4 ERR HALT host fell silent\n";
  ASSERT_EQ(::write(master, stale.data(), stale.size()), ssize_t(stale.size()));
  std::this_thread::sleep_for(50ms);
  char name[256];
  ASSERT_EQ(ttyname_r(slave, name, sizeof name), 0);
  auto link = open_serial(name, 115200);
  RaplEmulator controller(std::make_unique<FdTransport>(master, true, "pty master"), {});
  RaplDriver driver(std::move(link), RaplDriver::Options{});
  EXPECT_NO_THROW(driver.set_speed(50)) << "a stale reply was read as the answer";
  ::close(slave);
}

TEST(RaplEmulatorParser, AnswersEveryLineWithOneLineOfText) {
  RawController c;  // only for a transport that never speaks
  RaplEmulator controller(std::make_unique<FdTransport>(::dup(c.master), true, "pty master"), {});
  for (const std::string line : {"", "x", "1", "1 MOVE", "1 MOVE nan nan nan nan nan nan", "12345678901234567890 PING",
                                 "5 SPEED 1e999", "6 GRIP -0", "7 \x1b[2J", "8 LASER 2", "9 WHERE"}) {
    const std::string reply = controller.answer(line);
    EXPECT_TRUE(is_text_line(reply)) << printable(reply);
    EXPECT_EQ(reply.find('\n'), std::string::npos);
    EXPECT_TRUE(reply.find(" OK") != std::string::npos || reply.find(" ERR ") != std::string::npos) << printable(reply);
  }
}
