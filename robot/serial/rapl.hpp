// A line protocol modelled on the CRS C500C controller's RAPL-3, its host-side driver, and a
// controller emulator that speaks it on a pseudo-terminal, backed by a simulated arm.
//
// Protocol. Host to controller, one line each: "<seq> <VERB> [args]"; the controller answers every
// line with "<seq> OK [data]" or "<seq> ERR <code> <message>". Verbs (mm, degrees):
//   MOVE x y z rx ry rz    joint-interpolated move of the tool to the pose      -> OK
//   MOVES x y z rx ry rz   straight-line move                                   -> OK
//   SPEED pct              1..100 % of the maximum speed                        -> OK
//   GRIP width | OPEN      close to width / open fully                          -> OK
//   WHERE                  -> OK x y z rx ry rz grip
//   FINISH                 -> OK BUSY while moving, OK DONE when stopped
//   ABORT                  stop now                                             -> OK
//   PING                   heartbeat                                            -> OK
//   LASER 0|1              the wrist laser's output line off / on              -> OK
// Heartbeat: a controller that hears nothing for heartbeat_ms while the arm moves stops it and
// answers later motion verbs "ERR HALT host fell silent" until ABORT. So a host that dies, or a
// cable that is pulled mid-move, ends in a stopped arm.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "robot/serial/robot_error.hpp"
#include "robot/serial/line_transport.hpp"
#include "robot/serial/pose6.hpp"

namespace beamgrasp::robot {

// Pose6: x, y, z (mm), rx, ry, rz (deg); see robot/serial/pose6.hpp.

class RaplDriver {
 public:
  struct Options {
    std::chrono::milliseconds reply_timeout{2000};
    std::chrono::milliseconds motion_timeout{30000};
    std::chrono::milliseconds poll{40};  // FINISH polling while waiting: also the heartbeat
    // The safe stop: ABORT is sent again every stop_retry until the controller acknowledges it and
    // then reports the arm stopped (FINISH -> DONE), or stop_deadline passes.
    std::chrono::milliseconds stop_deadline{3000};
    std::chrono::milliseconds stop_retry{250};
  };
  RaplDriver(std::unique_ptr<LineTransport> link, Options options);

  void move(const Pose6& pose);           // joint-interpolated; returns once acknowledged
  void move_straight(const Pose6& pose);
  void set_speed(int percent);
  void grip(double width_mm);
  void open_gripper();
  Pose6 where(double* grip_width = nullptr);
  void wait_finished();                   // polls FINISH until DONE, within motion_timeout
  bool moving();                          // one FINISH: true while BUSY
  void abort();
  // The confirmed stop (Options::stop_deadline). Never throws: true when the controller confirmed
  // that the arm stopped, false when it did not in time (dead, frozen or babbling).
  bool stop_confirmed();
  void set_laser(bool on);
  const std::string& last_state() const { return last_state_; }

 private:
  // One send / wait-for-reply / map-status path for every command. On a timeout, a garbled or an
  // error reply during motion, the driver sends ABORT (best effort) before throwing.
  std::string transact(const std::string& command, bool motion);
  std::string transact_once(const std::string& command, bool motion);

  std::unique_ptr<LineTransport> link_;
  Options options_;
  long seq_ = 0;
  std::string last_state_ = "unknown";
};

// The controller emulator: answers the protocol on its end of the link from a thread, moving a
// simulated arm (tool pose interpolated at a set speed).
class RaplEmulator {
 public:
  // Binary: the reply to the fault verb carries bytes that are not text (a terminal escape, 0xff).
  enum class Fault { None, NoReply, Garbled, ErrorReply, DisconnectAfterAck, Binary };
  // What a simulated arm and scene behind the controller decide: whether a target can be reached
  // (an empty answer, or why not), and where the jaws stop when closing at the current pose.
  struct Backend {
    std::function<std::string(const Pose6& target)> check_reach;
    std::function<double(const Pose6& at, double from_width, double to_width)> close_jaws;
  };
  struct Options {
    double max_speed_mm_s = 250.0;
    std::chrono::milliseconds heartbeat{1000};
    Fault fault = Fault::None;
    std::string fault_verb = "MOVE";  // the verb the fault hits
    Backend backend;
    Pose6 home{400, 0, 300, 180, 0, 0};
  };
  RaplEmulator(std::unique_ptr<LineTransport> link, Options options);
  ~RaplEmulator();

  // The reply line the controller sends to `line` (the protocol's parser, as the thread uses it).
  std::string answer(const std::string& line);

  bool moving() const;
  bool halted() const;
  Pose6 pose() const;
  double grip() const;

 private:
  void run();
  std::string handle(const std::string& verb, const std::string& args);
  std::string answer_locked(const std::string& line, std::string& seq, std::string& verb);
  void advance();

  std::unique_ptr<LineTransport> link_;
  Options options_;
  mutable std::mutex mutex_;
  Pose6 pose_{400, 0, 300, 180, 0, 0}, start_{}, target_{};
  double grip_ = 60.0, speed_pct_ = 50.0;
  bool moving_ = false, halted_ = false, laser_ = false;
  std::chrono::steady_clock::time_point move_start_, last_heard_;
  double move_seconds_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace beamgrasp::robot
