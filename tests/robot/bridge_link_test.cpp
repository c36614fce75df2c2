// The robot bridge's link against a bridge that misbehaves on purpose (tests/robot/fake_bridge.py):
// a bridge that dies, hangs, sends garbage, refuses, floods or lies about ids ends in the typed error
// that names the request, within the stated time; heartbeats keep a long motion alive.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "robot/bridge/bridge_link.hpp"
#include "robot/serial/robot_error.hpp"

using namespace beamgrasp::robot;
using namespace std::chrono_literals;

namespace {

std::string fake(const std::string& args) {
  return "python3 " BEAMGRASP_SOURCE_DIR "/tests/robot/fake_bridge.py " + args;
}

BridgeTimeouts quick() {
  BridgeTimeouts t;
  t.start = 20s;  // the interpreter's start
  t.request = 1500ms;
  t.motion = 6s;
  t.heartbeat = 800ms;
  t.stop = 500ms;
  return t;
}

std::unique_ptr<BridgeLink> started(const std::string& args, BridgeTimeouts t = quick()) {
  auto link = BridgeLink::open(fake(args), t);
  link->request("hello", {{"protocol", kBridgeProtocol}}, BridgeWait::Start);
  return link;
}

double seconds_of(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class E>
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error of the expected type";
  return "";
}

}  // namespace

TEST(BridgeLink, AnswersRequestsInOrder) {
  auto link = started("");
  const auto pose = link->request("pose");
  EXPECT_EQ(pose["robot_from_tool"].size(), 16u);
  EXPECT_EQ(pose["width"].get<double>(), 60.0);
  EXPECT_EQ(link->request("gripper", {{"action", "close"}, {"width", 12.5}})["width"].get<double>(), 12.5);
  EXPECT_EQ(link->last_state(), "answered gripper #3");
}

TEST(BridgeLink, ABridgeThatDiesIsAConnectionErrorWithItsExitStatus) {
  auto link = started("--fault die --on move_to");
  const std::string m = message_of<ConnectionError>([&] { link->request("move_to", {{"wait", true}}, BridgeWait::Motion); });
  EXPECT_NE(m.find("move_to #2"), std::string::npos) << m;
  EXPECT_NE(m.find("exited with status 7"), std::string::npos) << m;
  // Every later request fails the same way, at once.
  EXPECT_LT(seconds_of([&] { EXPECT_THROW(link->request("stop", {}, BridgeWait::Stop), ConnectionError); }), 1.0);
}

TEST(BridgeLink, ABridgeThatHangsTimesOutWithinTheRequestLimit) {
  auto link = started("--fault hang --on pose");
  std::string m;
  const double s = seconds_of([&] { m = message_of<TimeoutError>([&] { link->request("pose"); }); });
  EXPECT_NE(m.find("pose #2"), std::string::npos) << m;
  EXPECT_GT(s, 1.3);
  EXPECT_LT(s, 3.0);
}

TEST(BridgeLink, HeartbeatsKeepAMotionAlivePastTheSilenceLimit) {
  auto link = started("--fault slow --on move_to --seconds 2.5");
  const double s = seconds_of([&] { link->request("move_to", {{"wait", true}}, BridgeWait::Motion); });
  EXPECT_GT(s, 2.3);
  EXPECT_GE(link->heartbeats(), 5);
}

TEST(BridgeLink, AMotionWhoseHeartbeatsStopTimesOut) {
  auto link = started("--fault hang-heartbeat --on move_to --seconds 5");
  std::string m;
  const double s = seconds_of([&] { m = message_of<TimeoutError>([&] { link->request("move_to", {}, BridgeWait::Motion); }); });
  EXPECT_NE(m.find("no heartbeat"), std::string::npos) << m;
  EXPECT_LT(s, 3.5);  // the last heartbeat near 1 s, then 0.8 s of silence (and slack for a loaded machine)
}

TEST(BridgeLink, GarbageIsAProtocolErrorShowingTheLine) {
  auto link = started("--fault garbage --on pose");
  const std::string m = message_of<ProtocolError>([&] { link->request("pose"); });
  EXPECT_NE(m.find("this is not json"), std::string::npos) << m;
}

TEST(BridgeLink, ARefusedMoveIsAMotionErrorWithTheBridgesReason) {
  auto link = started("--fault refuse --on move_to --code unreachable");
  const std::string m = message_of<MotionError>([&] { link->request("move_to", {}, BridgeWait::Motion); });
  EXPECT_NE(m.find("joint 3 would pass its limit"), std::string::npos) << m;
  EXPECT_NE(m.find("unreachable"), std::string::npos) << m;
}

TEST(BridgeLink, AnUnknownErrorCodeIsAProtocolError) {
  auto link = started("--fault refuse --on laser --code melted");
  EXPECT_THROW(link->request("laser", {{"on", true}}), ProtocolError);
}

TEST(BridgeLink, AnUnsupportedOptionalRequestIsNoReply) {
  auto link = started("--fault refuse --on verdict --code unsupported");
  EXPECT_FALSE(link->request_optional("verdict").has_value());
  EXPECT_TRUE(link->request_optional("pose").has_value());
}

TEST(BridgeLink, AnOverlongLineIsRefused) {
  auto link = started("--fault long --on pose");
  const std::string m = message_of<ProtocolError>([&] { link->request("pose"); });
  EXPECT_NE(m.find("over the limit of 65536"), std::string::npos) << m;
}

TEST(BridgeLink, ALateReplyIsSkippedAndAReplyToNoRequestIsRefused) {
  {
    auto link = started("--fault stale --on pose");
    EXPECT_NO_THROW(link->request("pose"));
  }
  auto link = started("--fault future --on pose");
  const std::string m = message_of<ProtocolError>([&] { link->request("pose"); });
  EXPECT_NE(m.find("never sent"), std::string::npos) << m;
}

TEST(BridgeLink, EscapeSequencesInAMessageNeverReachTheTerminal) {
  auto link = started("--fault control --on laser");
  const std::string m = message_of<MotionError>([&] { link->request("laser", {{"on", false}}); });
  EXPECT_EQ(m.find('\x1b'), std::string::npos) << m;
  EXPECT_NE(m.find("\\x1b[31mred"), std::string::npos) << m;
}

TEST(BridgeLink, ACommandThatCannotRunIsAConnectionError) {
  // The shell starts, the command does not: the hello finds the link closed (sh exits 127).
  auto link = BridgeLink::open("/nonexistent/bridge --flag", quick());
  const std::string m =
      message_of<ConnectionError>([&] { link->request("hello", {{"protocol", 1}}, BridgeWait::Start); });
  EXPECT_NE(m.find("status 127"), std::string::npos) << m;
}

TEST(BridgeLink, OverTcp) {
  const int port = 20000 + int(std::chrono::steady_clock::now().time_since_epoch().count() % 20000);
  auto server = BridgeLink::open(fake("--tcp " + std::to_string(port)), quick());  // the bridge, started
  std::unique_ptr<BridgeLink> link;
  for (int tries = 0; tries < 100 && !link; ++tries) {
    try {
      link = BridgeLink::open("tcp://127.0.0.1:" + std::to_string(port), quick());
    } catch (const ConnectionError&) {
      std::this_thread::sleep_for(100ms);  // the interpreter is still starting
    }
  }
  ASSERT_TRUE(link);
  EXPECT_EQ(link->request("hello", {{"protocol", 1}}, BridgeWait::Start)["protocol"].get<int>(), 1);
  EXPECT_EQ(link->request("pose")["moving"].get<bool>(), false);
  EXPECT_THROW(BridgeLink::open("tcp://127.0.0.1", quick()), ConnectionError);
  EXPECT_THROW(BridgeLink::open("tcp://127.0.0.1:1", quick()), ConnectionError);  // refused
}

TEST(Base64, DecodesStandardAlphabetAndRefusesTheRest) {
  EXPECT_EQ(decode_base64("aGVsbG8="), "hello");
  EXPECT_EQ(decode_base64("aGVsbG8"), "hello");
  EXPECT_EQ(decode_base64(""), "");
  EXPECT_EQ(decode_base64("/+8="), std::string("\xff\xef"));
  EXPECT_FALSE(decode_base64("aGVs bG8="));
  EXPECT_FALSE(decode_base64("a"));
  EXPECT_FALSE(decode_base64("aGVsbG8==="));
}

TEST(TakeStringField, TakesAPlainValueAndLeavesEscapesToTheParser) {
  std::string line = R"({"id": 3, "ok": true, "png_base64" : "aGVsbG8=", "time": 1.5})";
  EXPECT_EQ(take_string_field(line, "png_base64"), "aGVsbG8=");
  EXPECT_EQ(line, R"({"id": 3, "ok": true, "png_base64" : "", "time": 1.5})");
  std::string escaped = R"({"png_base64": "a\u0041"})";
  EXPECT_FALSE(take_string_field(escaped, "png_base64"));
  EXPECT_EQ(escaped, R"({"png_base64": "a\u0041"})");
  std::string missing = R"({"path": "/tmp/x.png"})";
  EXPECT_FALSE(take_string_field(missing, "png_base64"));
}
