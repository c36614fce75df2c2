#include "robot/bridge/bridge_link.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "robot/serial/robot_error.hpp"

extern char** environ;

namespace beamgrasp::robot {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// A write to a bridge that died must be an error, not the end of this process.
void ignore_sigpipe() {
  struct sigaction sa {};
  sa.sa_handler = SIG_IGN;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGPIPE, &sa, nullptr);
}

std::string shortened(const std::string& s, size_t n = 200) {
  return printable(s.size() > n ? s.substr(0, n) + "..." : s);
}

// "tcp://HOST:PORT" -> a connected socket, within `timeout`.
int connect_tcp(const std::string& target, milliseconds timeout) {
  const std::string rest = target.substr(6);
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == rest.size())
    throw ConnectionError("connect " + target, "not connected", "expected tcp://HOST:PORT");
  std::string host = rest.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  const std::string port = rest.substr(colon + 1);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &found); rc != 0)
    throw ConnectionError("connect " + target, "not connected", gai_strerror(rc));
  std::string why = "no address";
  for (addrinfo* a = found; a; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) continue;
    int rc = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      rc = ::poll(&p, 1, int(timeout.count())) == 1 ? 0 : -1;
      int err = rc == 0 ? 0 : ETIMEDOUT;
      socklen_t len = sizeof err;
      if (rc == 0) getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      if (err != 0) {
        errno = err;
        rc = -1;
      }
    }
    if (rc == 0) {
      ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
      freeaddrinfo(found);
      return fd;
    }
    why = std::strerror(errno);
    ::close(fd);
  }
  freeaddrinfo(found);
  throw ConnectionError("connect " + target, "not connected", why);
}

}  // namespace

std::optional<std::string> take_string_field(std::string& line, const std::string& key) {
  const std::string quoted = "\"" + key + "\"";
  const size_t k = line.find(quoted);
  if (k == std::string::npos) return std::nullopt;
  size_t i = k + quoted.size();
  while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  if (i >= line.size() || line[i] != ':') return std::nullopt;
  ++i;
  while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  if (i >= line.size() || line[i] != '"') return std::nullopt;
  const size_t begin = i + 1;
  const size_t end = line.find('"', begin);
  if (end == std::string::npos) return std::nullopt;
  if (line.find('\\', begin) < end) return std::nullopt;  // escapes: the JSON parser's business
  std::string value = line.substr(begin, end - begin);
  line.erase(begin, end - begin);
  return value;
}

// The child process of a command-line bridge: its own process group, so that ending it ends
// whatever the shell started.
struct BridgeLink::Peer {
  pid_t pid = -1;
  std::optional<int> status;  // once reaped

  std::optional<int> reap(milliseconds within) {
    const auto until = Clock::now() + within;
    for (;;) {
      if (status) return status;
      int st = 0;
      const pid_t r = ::waitpid(pid, &st, WNOHANG);
      if (r == pid) status = st;
      else if (r < 0) status = -1;
      if (status || Clock::now() >= until) return status;
      std::this_thread::sleep_for(milliseconds(20));
    }
  }
  std::string exit_words() {
    const auto st = reap(milliseconds(300));
    if (!st) return "still running";
    if (*st < 0) return "exited";
    if (WIFEXITED(*st)) return "exited with status " + std::to_string(WEXITSTATUS(*st));
    if (WIFSIGNALED(*st)) return std::string("killed by signal ") + std::to_string(WTERMSIG(*st));
    return "exited";
  }
  void end() {
    if (reap(milliseconds(2000))) return;
    ::kill(-pid, SIGTERM);
    if (reap(milliseconds(1000))) return;
    ::kill(-pid, SIGKILL);
    reap(milliseconds(1000));
  }
};

std::unique_ptr<BridgeLink> BridgeLink::open(const std::string& target, BridgeTimeouts timeouts) {
  ignore_sigpipe();
  if (target.empty()) throw ConnectionError("start bridge", "not started", "the bridge command is empty");
  if (target.rfind("tcp://", 0) == 0) {
    const int fd = connect_tcp(target, timeouts.start);
    auto t = std::make_unique<FdTransport>(fd, true, "bridge " + target);
    t->set_line_limit(kMaxBridgeLineBytes);
    return std::unique_ptr<BridgeLink>(new BridgeLink(std::move(t), nullptr, target, timeouts));
  }
  int to_child[2], from_child[2];
  if (::pipe2(to_child, O_CLOEXEC) != 0) throw ConnectionError("start bridge", "not started", std::strerror(errno));
  if (::pipe2(from_child, O_CLOEXEC) != 0) {
    ::close(to_child[0]);
    ::close(to_child[1]);
    throw ConnectionError("start bridge", "not started", std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, to_child[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, from_child[1], STDOUT_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
  std::string sh = "sh", dash_c = "-c", command = target;
  char* argv[] = {sh.data(), dash_c.data(), command.data(), nullptr};
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/bin/sh", &actions, &attr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(to_child[0]);
  ::close(from_child[1]);
  if (rc != 0) {
    ::close(to_child[1]);
    ::close(from_child[0]);
    throw ConnectionError("start bridge '" + shortened(target) + "'", "not started", std::strerror(rc));
  }
  auto peer = std::make_unique<Peer>();
  peer->pid = pid;
  auto t = std::make_unique<FdTransport>(from_child[0], to_child[1], true, "bridge '" + shortened(target, 80) + "'");
  t->set_line_limit(kMaxBridgeLineBytes);
  return std::unique_ptr<BridgeLink>(new BridgeLink(std::move(t), std::move(peer), target, timeouts));
}

BridgeLink::BridgeLink(std::unique_ptr<FdTransport> transport, std::unique_ptr<Peer> peer, std::string name,
                       BridgeTimeouts timeouts)
    : transport_(std::move(transport)), peer_(std::move(peer)), name_(std::move(name)), timeouts_(timeouts) {}

BridgeLink::~BridgeLink() {
  transport_->close_write();
  if (peer_) peer_->end();
}

std::string BridgeLink::gone(const std::string& what) const {
  return peer_ ? what + " (the bridge " + peer_->exit_words() + ")" : what;
}

nlohmann::json BridgeLink::request(const std::string& op, nlohmann::json fields, BridgeWait wait) {
  const long id = next_id_++;
  last_code_.clear();
  nlohmann::json msg = {{"id", id}, {"op", op}};
  for (auto& [k, v] : fields.items()) msg[k] = v;
  const std::string line = msg.dump(-1, ' ', true);  // ASCII: no control byte reaches the bridge
  if (line.size() > kMaxBridgeLineBytes)
    throw ProtocolError(op, last_state_, "the request is " + std::to_string(line.size()) + " bytes, over the limit of " +
                                             std::to_string(kMaxBridgeLineBytes));
  const std::string command = op + " #" + std::to_string(id);
  try {
    transport_->write_line(line);
  } catch (const ConnectionError&) {
    throw ConnectionError(command, last_state_, gone(name_ + ": the link is gone"));
  }
  last_state_ = "sent " + command;
  const milliseconds total = wait == BridgeWait::Start     ? timeouts_.start
                             : wait == BridgeWait::Motion  ? timeouts_.motion
                             : wait == BridgeWait::Stop    ? timeouts_.stop
                                                           : timeouts_.request;
  const auto start = Clock::now();
  const auto give_up = start + total;
  // A motion's reply may come late, but its heartbeats may not: silence means the bridge hangs.
  auto quiet_until = wait == BridgeWait::Motion ? start + std::max(timeouts_.heartbeat, timeouts_.request) : give_up;
  transport_->set_line_limit(op == "image" ? kMaxBridgeImageLineBytes : kMaxBridgeLineBytes);
  for (;;) {
    const auto until = std::min(give_up, quiet_until);
    const auto left = std::chrono::duration_cast<milliseconds>(until - Clock::now());
    std::optional<std::string> got;
    try {
      got = left.count() > 0 ? transport_->read_line(left) : std::nullopt;
    } catch (const ConnectionError&) {
      transport_->set_line_limit(kMaxBridgeLineBytes);
      throw ConnectionError(command, last_state_, gone(name_ + ": the bridge closed the link"));
    } catch (const ProtocolError& e) {
      transport_->set_line_limit(kMaxBridgeLineBytes);
      throw ProtocolError(command, last_state_, e.detail());
    }
    if (!got) {
      transport_->set_line_limit(kMaxBridgeLineBytes);
      const double s = std::chrono::duration<double>(Clock::now() - start).count();
      const bool silent = wait == BridgeWait::Motion && Clock::now() < give_up;
      throw TimeoutError(command, last_state_,
                         gone(name_ + (silent ? ": no reply and no heartbeat for " : ": no reply in ") +
                              std::to_string(int(std::lround(s * 1000))) + " ms"));
    }
    // An image reply's inline PNG is taken out before the line is parsed: base64 needs no JSON
    // unescaping, and a megabyte string through the JSON lexer costs more than the frame's decode.
    std::optional<std::string> payload = op == "image" ? take_string_field(*got, "png_base64") : std::nullopt;
    nlohmann::json reply = nlohmann::json::parse(*got, nullptr, false);
    if (payload && reply.is_object()) reply["png_base64"] = std::move(*payload);
    if (reply.is_discarded() || !reply.is_object() || !reply.contains("id") || !reply["id"].is_number_integer()) {
      transport_->set_line_limit(kMaxBridgeLineBytes);
      throw ProtocolError(command, last_state_, name_ + ": not a reply (a JSON object with an integer id): '" +
                                                    shortened(*got) + "'");
    }
    const long got_id = reply["id"].get<long>();
    if (reply.value("heartbeat", false) == true) {
      if (got_id == id) {
        ++heartbeats_;
        quiet_until = Clock::now() + timeouts_.heartbeat;
      }
      continue;
    }
    if (got_id < id) continue;  // the late reply of a request that already timed out
    transport_->set_line_limit(kMaxBridgeLineBytes);
    if (got_id != id)
      throw ProtocolError(command, last_state_, name_ + ": a reply to request #" + std::to_string(got_id) +
                                                    ", which was never sent");
    const bool ok = reply.contains("ok") && reply["ok"].is_boolean() && reply["ok"].get<bool>();
    if (ok) {
      last_state_ = "answered " + command;
      return reply;
    }
    std::string code = "fault", message = "the bridge refused without saying why";
    if (const auto e = reply.find("error"); e != reply.end() && e->is_object()) {
      if (e->contains("code") && (*e)["code"].is_string()) code = (*e)["code"].get<std::string>();
      if (e->contains("message") && (*e)["message"].is_string()) message = (*e)["message"].get<std::string>();
    }
    last_code_ = code;
    last_state_ = "refused " + command + " (" + shortened(code, 40) + ")";
    const std::string why = name_ + ": " + shortened(code, 40) + ": " + shortened(message, 300);
    if (code == "unreachable" || code == "refused" || code == "fault") throw MotionError(command, last_state_, why);
    throw ProtocolError(command, last_state_, why);
  }
}

std::optional<nlohmann::json> BridgeLink::request_optional(const std::string& op, nlohmann::json fields,
                                                           BridgeWait wait) {
  try {
    return request(op, std::move(fields), wait);
  } catch (const ProtocolError& e) {
    if (last_code_ == "unsupported") return std::nullopt;
    throw;
  }
}

std::optional<std::string> decode_base64(const std::string& text) {
  static const auto table = [] {
    std::array<int, 256> t{};
    t.fill(-1);
    const std::string a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < a.size(); ++i) t[static_cast<unsigned char>(a[i])] = int(i);
    return t;
  }();
  size_t n = text.size();
  while (n > 0 && text[n - 1] == '=' && text.size() - n < 2) --n;
  if (n % 4 == 1) return std::nullopt;
  std::string out(n / 4 * 3 + (n % 4 ? n % 4 - 1 : 0), '\0');
  const auto* in = reinterpret_cast<const unsigned char*>(text.data());
  size_t o = 0, i = 0;
  for (; i + 4 <= n; i += 4) {  // four characters, three bytes
    const int a = table[in[i]], b = table[in[i + 1]], c = table[in[i + 2]], d = table[in[i + 3]];
    if ((a | b | c | d) < 0) return std::nullopt;
    const unsigned v = (unsigned(a) << 18) | (unsigned(b) << 12) | (unsigned(c) << 6) | unsigned(d);
    out[o++] = char(v >> 16);
    out[o++] = char((v >> 8) & 0xff);
    out[o++] = char(v & 0xff);
  }
  if (i < n) {  // the last two or three characters
    unsigned v = 0;
    for (size_t k = i; k < n; ++k) {
      const int t = table[in[k]];
      if (t < 0) return std::nullopt;
      v = (v << 6) | unsigned(t);
    }
    v <<= 6 * (4 - (n - i));
    out[o++] = char(v >> 16);
    if (n - i == 3) out[o++] = char((v >> 8) & 0xff);
  }
  return out;
}

}  // namespace beamgrasp::robot
