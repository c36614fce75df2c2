// The robot bridge's wire (docs/robot-bridge.md): one JSON object a line, over a child process's
// stdin and stdout or over a TCP connection. Each request carries an id and its reply names it; a
// motion's heartbeats keep it alive past the request timeout; an error reply becomes the typed robot
// error its code names (robot/serial/robot_error.hpp), so a bridge fails like the serial driver.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "io/limits.hpp"
#include "robot/serial/line_transport.hpp"

namespace beamgrasp::robot {

inline constexpr int kBridgeProtocol = 1;
// A control line, either way; what the bridge sends is also checked as text (is_text_line).
inline constexpr size_t kMaxBridgeLineBytes = 64 * 1024;
// An image reply: an inline PNG within the README's image file limit, in base64 (4 bytes for 3),
// and the reply's other fields.
inline constexpr size_t kMaxBridgeImageLineBytes =
    size_t(io::limits::kMaxImageFileBytes) / 3 * 4 + 4 + kMaxBridgeLineBytes;

struct BridgeTimeouts {
  std::chrono::milliseconds start{30000};     // the hello reply after the bridge starts (imports take time)
  std::chrono::milliseconds request{10000};   // any other reply
  std::chrono::milliseconds motion{60000};    // a motion, from its request to its reply
  std::chrono::milliseconds heartbeat{3000};  // silence allowed while a motion runs (heartbeats come each second)
  std::chrono::milliseconds stop{2000};       // each try of a stop
  int stop_tries = 3;
};

// How long a request may wait for its reply.
enum class BridgeWait { Start, Request, Motion, Stop };

class BridgeLink {
 public:
  // `target` is "tcp://HOST:PORT" (a bridge already listening) or a command line, run by /bin/sh
  // in its own process group with its stdin and stdout as the link (its stderr is ours). Throws
  // ConnectionError when the command cannot start or the connection is refused.
  static std::unique_ptr<BridgeLink> open(const std::string& target, BridgeTimeouts timeouts = {});
  // Closes the link; a child process is given 2 s to exit on end of file, then terminated.
  ~BridgeLink();
  BridgeLink(const BridgeLink&) = delete;
  BridgeLink& operator=(const BridgeLink&) = delete;

  // Sends {"id": N, "op": op, ...fields} and returns the reply (its "ok" true). Throws
  // TimeoutError (no reply, or no heartbeat while a motion runs), ConnectionError (the bridge
  // closed the link or exited: the message gives its exit status), ProtocolError (a line that is
  // not a JSON object, a reply to no request, an error reply "bad_request" or "unsupported", or
  // any code the spec does not name), MotionError ("unreachable", "refused", "fault").
  nlohmann::json request(const std::string& op, nlohmann::json fields = nlohmann::json::object(),
                         BridgeWait wait = BridgeWait::Request);
  // The same, but nullopt when the bridge answers "unsupported" (an optional request).
  std::optional<nlohmann::json> request_optional(const std::string& op, nlohmann::json fields = nlohmann::json::object(),
                                                 BridgeWait wait = BridgeWait::Request);

  const std::string& name() const { return name_; }
  // The last request and what the bridge answered, for error messages ("last state").
  const std::string& last_state() const { return last_state_; }
  const BridgeTimeouts& timeouts() const { return timeouts_; }
  // Heartbeats received so far (a motion's).
  long heartbeats() const { return heartbeats_; }

 private:
  struct Peer;
  BridgeLink(std::unique_ptr<FdTransport> transport, std::unique_ptr<Peer> peer, std::string name,
             BridgeTimeouts timeouts);
  std::string gone(const std::string& what) const;

  std::unique_ptr<FdTransport> transport_;
  std::unique_ptr<Peer> peer_;  // the child process, when there is one
  std::string name_;
  BridgeTimeouts timeouts_;
  long next_id_ = 1;
  long heartbeats_ = 0;
  std::string last_state_ = "nothing sent";
  std::string last_code_;  // the last error reply's code
};

// A string field's value taken out of a JSON line (the line keeps the key with an empty string),
// when it holds no escape; nullopt (the line unchanged) otherwise.
std::optional<std::string> take_string_field(std::string& line, const std::string& key);

// Decodes standard base64 (RFC 4648, padding optional, no line breaks): an image reply's inline
// PNG. nullopt for anything else.
std::optional<std::string> decode_base64(const std::string& text);

}  // namespace beamgrasp::robot
