#include "robot/serial/rapl.hpp"

#include <cmath>
#include <sstream>

namespace beamgrasp::robot {

namespace {

std::string pose_args(const Pose6& p) {
  std::ostringstream s;
  s.precision(10);
  for (double v : p) s << " " << v;
  return s.str();
}

bool parse_pose(std::istringstream& in, Pose6& p) {
  for (double& v : p)
    if (!(in >> v) || !std::isfinite(v)) return false;
  return true;
}

}  // namespace

// ---- driver ----

RaplDriver::RaplDriver(std::unique_ptr<LineTransport> link, Options options)
    : link_(std::move(link)), options_(options) {}

std::string RaplDriver::transact(const std::string& command, bool motion) {
  try {
    return transact_once(command, motion);
  } catch (const ConnectionError& e) {
    // The transport knows no command: name it, with the last state, for the user.
    if (e.command() == command) throw;
    last_state_ = "link lost while " + last_state_;
    throw ConnectionError(command, last_state_, e.what());
  }
}

std::string RaplDriver::transact_once(const std::string& command, bool motion) {
  const long seq = ++seq_;
  auto safe_abort = [&] {
    if (!motion) return;
    try {
      link_->write_line(std::to_string(++seq_) + " ABORT");
    } catch (...) {
    }
  };
  link_->write_line(std::to_string(seq) + " " + command);
  const auto deadline = std::chrono::steady_clock::now() + options_.reply_timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    std::optional<std::string> line;
    if (left.count() > 0) {
      try {
        line = link_->read_line(left);
      } catch (const ProtocolError& e) {  // not text, or too long: name the command it answered
        safe_abort();
        throw ProtocolError(command, last_state_, e.detail());
      }
    }
    if (!line) {
      safe_abort();
      throw TimeoutError(command, last_state_, "no reply within " + std::to_string(options_.reply_timeout.count()) + " ms");
    }
    std::istringstream in(*line);
    long got = -1;
    std::string status;
    if (!(in >> got >> status) || (status != "OK" && status != "ERR")) {
      safe_abort();
      throw ProtocolError(command, last_state_, "unreadable reply '" + printable(*line) + "'");
    }
    if (got < seq) continue;  // a late answer to an earlier command (an ABORT after a timeout)
    if (got != seq) {
      safe_abort();
      throw ProtocolError(command, last_state_, "reply to command " + std::to_string(got) + ", expected " + std::to_string(seq));
    }
    std::string rest;
    std::getline(in, rest);
    if (!rest.empty() && rest.front() == ' ') rest.erase(0, 1);
    if (status == "ERR") {
      rest = printable(rest);
      last_state_ = "error: " + rest;
      safe_abort();
      throw MotionError(command, last_state_, rest);
    }
    return rest;
  }
}

void RaplDriver::move(const Pose6& p) {
  transact("MOVE" + pose_args(p), true);
  last_state_ = "moving to" + pose_args(p);
}

void RaplDriver::move_straight(const Pose6& p) {
  transact("MOVES" + pose_args(p), true);
  last_state_ = "moving straight to" + pose_args(p);
}

void RaplDriver::set_speed(int pct) { transact("SPEED " + std::to_string(pct), false); }
void RaplDriver::grip(double w) { transact("GRIP " + std::to_string(w), true); }
void RaplDriver::open_gripper() { transact("OPEN", true); }
void RaplDriver::set_laser(bool on) { transact(on ? "LASER 1" : "LASER 0", false); }

bool RaplDriver::stop_confirmed() {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + options_.stop_deadline;
  long first_abort = seq_ + 1;
  bool acknowledged = false;
  while (Clock::now() < deadline) {
    const long seq = ++seq_;
    const std::string verb = acknowledged ? "FINISH" : "ABORT";
    try {
      link_->write_line(std::to_string(seq) + " " + verb);
    } catch (const RobotError&) {
      return false;  // the link is gone: nothing can confirm the stop
    }
    const auto try_until = std::min(deadline, Clock::now() + options_.stop_retry);
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(try_until - Clock::now());
      if (left.count() <= 0) break;
      std::optional<std::string> line;
      try {
        line = link_->read_line(left);
      } catch (const ConnectionError&) {
        return false;
      } catch (const RobotError&) {
        continue;  // a babbled line: keep listening until the deadline
      }
      if (!line) break;
      std::istringstream in(*line);
      long got = -1;
      std::string status, rest;
      if (!(in >> got >> status) || status != "OK") continue;
      in >> rest;
      if (!acknowledged && got >= first_abort && got <= seq) {
        acknowledged = true;
        break;
      }
      if (acknowledged && got == seq) {
        if (rest == "DONE") {
          last_state_ = "stopped (confirmed)";
          return true;
        }
        std::this_thread::sleep_for(options_.poll);  // still BUSY: ask again
        break;
      }
    }
    if (!acknowledged) first_abort = std::min(first_abort, seq);
  }
  last_state_ = "stop NOT confirmed";
  return false;
}

void RaplDriver::abort() {
  transact("ABORT", false);
  last_state_ = "stopped (aborted)";
}

Pose6 RaplDriver::where(double* grip_width) {
  std::istringstream in(transact("WHERE", false));
  Pose6 p{};
  double g = 0;
  if (!parse_pose(in, p) || !(in >> g)) throw ProtocolError("WHERE", last_state_, "unreadable pose");
  if (grip_width) *grip_width = g;
  last_state_ = "at" + pose_args(p);
  return p;
}

bool RaplDriver::moving() {
  const std::string r = transact("FINISH", true);
  if (r != "BUSY" && r != "DONE") throw ProtocolError("FINISH", last_state_, "unexpected '" + r + "'");
  return r == "BUSY";
}

void RaplDriver::wait_finished() {
  const auto deadline = std::chrono::steady_clock::now() + options_.motion_timeout;
  for (;;) {
    const std::string r = transact("FINISH", true);
    if (r == "DONE") {
      last_state_ = "stopped";
      return;
    }
    if (r != "BUSY") throw ProtocolError("FINISH", last_state_, "unexpected '" + r + "'");
    if (std::chrono::steady_clock::now() > deadline) {
      try {
        abort();
      } catch (...) {
      }
      throw TimeoutError("FINISH", last_state_, "the motion did not end in time");
    }
    std::this_thread::sleep_for(options_.poll);
  }
}

// ---- emulator ----

RaplEmulator::RaplEmulator(std::unique_ptr<LineTransport> link, Options options)
    : link_(std::move(link)), options_(std::move(options)) {
  pose_ = options_.home;
  last_heard_ = std::chrono::steady_clock::now();
  thread_ = std::thread([this] { run(); });
}

RaplEmulator::~RaplEmulator() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

bool RaplEmulator::moving() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return moving_;
}
bool RaplEmulator::halted() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return halted_;
}
Pose6 RaplEmulator::pose() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pose_;
}
double RaplEmulator::grip() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return grip_;
}

void RaplEmulator::advance() {
  // Called with the mutex held: the arm's progress, and the heartbeat watchdog.
  if (!moving_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_heard_ > options_.heartbeat) {
    moving_ = false;  // the host fell silent: stop where the arm is
    halted_ = true;
    return;
  }
  const double t = std::chrono::duration<double>(now - move_start_).count();
  const double f = move_seconds_ > 0 ? std::min(1.0, t / move_seconds_) : 1.0;
  for (int i = 0; i < 6; ++i) pose_[i] = start_[i] + f * (target_[i] - start_[i]);
  if (f >= 1.0) moving_ = false;
}

std::string RaplEmulator::handle(const std::string& verb, const std::string& args) {
  std::istringstream in(args);
  if (verb == "PING") return "OK";
  if (verb == "ABORT") {
    moving_ = false;
    halted_ = false;
    return "OK";
  }
  if (verb == "LASER") {
    int on = -1;
    if (!(in >> on) || (on != 0 && on != 1)) return "ERR SYNTAX expected LASER 0 or 1";
    laser_ = on == 1;
    return "OK";
  }
  if (verb == "WHERE") return "OK" + pose_args(pose_) + " " + std::to_string(grip_);
  if (verb == "FINISH") return moving_ ? "OK BUSY" : "OK DONE";
  if (verb == "SPEED") {
    double pct = 0;
    if (!(in >> pct) || pct < 1 || pct > 100) return "ERR RANGE speed must be 1..100";
    speed_pct_ = pct;
    return "OK";
  }
  if (halted_) return "ERR HALT host fell silent; send ABORT";
  if (verb == "MOVE" || verb == "MOVES") {
    Pose6 p{};
    if (!parse_pose(in, p)) return "ERR SYNTAX expected x y z rx ry rz";
    if (p[2] < 0) return "ERR REACH the pose is below the table";
    if (options_.backend.check_reach) {
      const std::string why = options_.backend.check_reach(p);
      if (!why.empty()) return "ERR REACH " + why;
    }
    start_ = pose_;
    target_ = p;
    const double dist = std::hypot(p[0] - pose_[0], p[1] - pose_[1], p[2] - pose_[2]);
    move_seconds_ = dist / (options_.max_speed_mm_s * speed_pct_ / 100.0);
    move_start_ = std::chrono::steady_clock::now();
    moving_ = true;
    return "OK";
  }
  if (verb == "GRIP" || verb == "OPEN") {
    double w = 60.0;
    if (verb == "GRIP" && (!(in >> w) || w < 0 || w > 60)) return "ERR RANGE width must be 0..60 mm";
    // Closing stops on whatever lies between the jaws (the simulated scene), opening does not.
    grip_ = options_.backend.close_jaws && w < grip_ ? options_.backend.close_jaws(pose_, grip_, w) : w;
    return "OK";
  }
  return "ERR SYNTAX unknown verb " + verb;
}

std::string RaplEmulator::answer_locked(const std::string& line, std::string& seq, std::string& verb) {
  std::istringstream in(line);
  in >> seq >> verb;
  std::string args;
  std::getline(in, args);
  // The sequence number is echoed: keep it to digits so a reply is always one parseable line.
  if (seq.empty() || seq.size() > 18 || seq.find_first_not_of("0123456789") != std::string::npos) {
    seq = "0";
    return "ERR SYNTAX expected <seq> <VERB> [args]";
  }
  if (verb == "BADLINE") return "ERR SYNTAX not a text line";
  std::string reply = handle(verb, args);
  for (char& c : reply)
    if (c < 0x20 || c >= 0x7f) c = '?';
  return reply;
}

std::string RaplEmulator::answer(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  advance();
  std::string seq, verb;
  const std::string reply = answer_locked(line, seq, verb);
  return seq + " " + reply;
}

void RaplEmulator::run() {
  while (!stop_) {
    std::optional<std::string> line;
    try {
      line = link_->read_line(std::chrono::milliseconds(10));
    } catch (const ConnectionError&) {
      std::lock_guard<std::mutex> lock(mutex_);
      moving_ = false;  // the link is gone: a controller stops the arm
      halted_ = true;
      return;
    } catch (const ProtocolError&) {
      line = std::string("0 BADLINE");  // not text or too long: answered as a syntax error
    }
    std::lock_guard<std::mutex> lock(mutex_);
    advance();
    if (!line) continue;
    last_heard_ = std::chrono::steady_clock::now();
    std::string seq, verb;
    std::string reply = answer_locked(*line, seq, verb);
    const bool hit = verb == options_.fault_verb && options_.fault != Fault::None;
    if (hit && options_.fault == Fault::NoReply) continue;
    if (hit && options_.fault == Fault::Garbled) reply = "#~!garbage";
    if (hit && options_.fault == Fault::Binary) reply = "OK \x1b]0;owned\x07\xff\xfe";
    if (hit && options_.fault == Fault::ErrorReply) {
      moving_ = false;
      reply = "ERR FAULT joint 3 servo error";
    }
    try {
      link_->write_line(reply == "#~!garbage" ? reply : seq + " " + reply);
    } catch (const ConnectionError&) {
      moving_ = false;
      halted_ = true;
      return;
    }
    if (hit && options_.fault == Fault::DisconnectAfterAck) {
      link_.reset();  // pull the cable; the arm stops with the link
      moving_ = false;
      halted_ = true;
      return;
    }
  }
}

}  // namespace beamgrasp::robot
