// The real driver against the controller emulator on a pseudo-terminal, with injected faults:
// each ends in a stopped arm and a typed error naming the command, never an unacknowledged motion.
#include <gtest/gtest.h>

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
