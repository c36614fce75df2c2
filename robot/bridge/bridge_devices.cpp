#include "robot/bridge/bridge_devices.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>

#include <opencv2/imgcodecs.hpp>  // the IMREAD_* flags
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "io/image_file.hpp"
#include "io/json_fields.hpp"
#include "io/png_codec.hpp"
#include "robot/serial/robot_error.hpp"

namespace beamgrasp::robot {

namespace {

using nlohmann::json;

double host_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A reply's field, or ProtocolError naming the request and the field.
const json& field(const json& reply, const std::string& key, const std::string& op, const BridgeLink& link) {
  const auto it = reply.find(key);
  if (it == reply.end())
    throw ProtocolError(op, link.last_state(), link.name() + ": the reply to " + op + " has no '" + key + "'");
  return *it;
}

double number_field(const json& reply, const std::string& key, const std::string& op, const BridgeLink& link) {
  const json& v = field(reply, key, op, link);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw ProtocolError(op, link.last_state(), link.name() + ": '" + key + "' in the reply to " + op + " is not a finite number");
  return v.get<double>();
}

json pose_field(const Pose& p) { return io::pose_json(p); }

// An inline PNG's size from its header (the IHDR chunk is first), before anything is decoded.
std::optional<cv::Size> png_header_size(const std::string& b) {
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 24 || std::memcmp(b.data(), sig, 8) != 0 || b.compare(12, 4, "IHDR") != 0) return std::nullopt;
  const auto be32 = [&](size_t o) {
    const auto* p = reinterpret_cast<const unsigned char*>(b.data()) + o;
    return (std::int64_t(p[0]) << 24) | (std::int64_t(p[1]) << 16) | (std::int64_t(p[2]) << 8) | std::int64_t(p[3]);
  };
  return cv::Size(int(std::min<std::int64_t>(be32(16), 1 << 30)), int(std::min<std::int64_t>(be32(20), 1 << 30)));
}

}  // namespace

BridgeHello say_hello(BridgeLink& link, const Pose& flange_from_tool, double max_opening) {
  const json reply = link.request("hello",
                                  {{"protocol", kBridgeProtocol},
                                   {"beamgrasp", BEAMGRASP_VERSION},
                                   {"flange_from_tool", pose_field(flange_from_tool)},
                                   {"max_opening", max_opening}},
                                  BridgeWait::Start);
  const json& protocol = field(reply, "protocol", "hello", link);
  if (!protocol.is_number_integer() || protocol.get<int>() != kBridgeProtocol)
    throw ProtocolError("hello", link.last_state(),
                        link.name() + ": speaks protocol " + printable(protocol.dump()) + ", this program " +
                            std::to_string(kBridgeProtocol));
  BridgeHello h;
  if (const auto b = reply.find("bridge"); b != reply.end() && b->is_string()) h.bridge = printable(b->get<std::string>());
  if (reply.contains("frame_period_s")) {
    h.frame_period_s = number_field(reply, "frame_period_s", "hello", link);
    if (!(h.frame_period_s > 0 && h.frame_period_s <= 10))
      throw ProtocolError("hello", link.last_state(), link.name() + ": frame_period_s must be in (0, 10] s");
  }
  if (const auto v = reply.find("verdict"); v != reply.end() && v->is_boolean()) h.reports_verdict = v->get<bool>();
  return h;
}

BridgeRobot::BridgeRobot(BridgeLink& link, const MotionPlanner& planner, const Pose& flange_from_tool,
                         double max_opening, double grip_force_n, const Joints& home)
    : link_(link), planner_(planner), flange_from_tool_(flange_from_tool), tool_from_flange_(rigid_inverse(flange_from_tool)),
      max_opening_(max_opening), grip_force_n_(grip_force_n), joints_(home) {}

Pose BridgeRobot::flange_of(const json& reply, const std::string& op) const {
  // The flange's pose where the bridge gives it (exact, no tool offset to undo), else the tool's.
  const bool flange = reply.contains("robot_from_flange");
  const std::string key = flange ? "robot_from_flange" : "robot_from_tool";
  const json& p = field(reply, key, op, link_);
  try {
    const Pose pose = io::rigid_pose(p, key);
    return flange ? pose : Pose(pose * tool_from_flange_);
  } catch (const InputError& e) {
    throw ProtocolError(op, link_.last_state(), link_.name() + ": the reply to " + op + ": " + e.what());
  }
}

namespace {
std::optional<double> seconds_in(const json& reply) {
  const auto s = reply.find("seconds");
  if (s == reply.end() || !s->is_number() || !std::isfinite(s->get<double>()) || s->get<double>() < 0) return std::nullopt;
  return s->get<double>();
}
}  // namespace

void BridgeRobot::account(const json& reply, double host_s) {
  // The bridge's own account of the motion's time, when it keeps one (a simulator's clock): what a
  // move that did not wait said when it started, and what its wait says.
  const std::optional<double> s = seconds_in(reply);
  if (s || pending_seconds_) motion_seconds_ += s.value_or(0) + pending_seconds_.value_or(0);
  else motion_seconds_ += host_s;
  pending_seconds_.reset();
}

void BridgeRobot::move(const Pose& target, MotionKind kind, const std::string& name, double speed_mm_s, bool wait) {
  wait_until_stopped();
  const RobotState s = state();
  // Checked with the arm model before anything is sent: a refused move leaves the arm where it is.
  const PlannedMotion plan = planner_.plan(s.joints, target, kind, name, speed_mm_s, s.gripper_width);
  const double t0 = host_seconds();
  const json reply = link_.request("move_to",
                                   {{"robot_from_tool", pose_field(target * flange_from_tool_)},
                                    {"robot_from_flange", pose_field(target)},
                                    {"motion", kind == MotionKind::Straight ? "straight" : "joint"},
                                    {"speed_mm_s", speed_mm_s},
                                    {"name", name},
                                    {"wait", wait}},
                                   wait ? BridgeWait::Motion : BridgeWait::Request);
  joints_ = plan.path.back();
  if (wait) {
    account(reply, host_seconds() - t0);
  } else {
    moving_ = true;
    move_started_ = t0;
    pending_seconds_ = seconds_in(reply);
  }
}

void BridgeRobot::wait_until_stopped() {
  if (!moving_) return;
  const json reply = link_.request("wait", json::object(), BridgeWait::Motion);
  moving_ = false;
  account(reply, host_seconds() - move_started_);
}

double BridgeRobot::close_gripper(double width) {
  wait_until_stopped();
  if (!(width >= 0 && width <= max_opening_))
    throw MotionError("gripper close " + std::to_string(width), link_.last_state(),
                      "width outside the gripper's range 0.." + std::to_string(max_opening_) + " mm");
  const double t0 = host_seconds();
  const json reply = link_.request(
      "gripper", {{"action", "close"}, {"width", width}, {"force_n", grip_force_n_}}, BridgeWait::Motion);
  account(reply, host_seconds() - t0);
  const double w = number_field(reply, "width", "gripper", link_);
  if (w < -1 || w > max_opening_ + 1)
    throw ProtocolError("gripper", link_.last_state(), link_.name() + ": the jaws stopped at " + std::to_string(w) +
                                                           " mm, outside the gripper's range");
  return w;
}

void BridgeRobot::open_gripper(double width) {
  wait_until_stopped();
  if (!(width >= 0 && width <= max_opening_))
    throw MotionError("gripper open " + std::to_string(width), link_.last_state(),
                      "width outside the gripper's range 0.." + std::to_string(max_opening_) + " mm");
  const double t0 = host_seconds();
  const json reply = link_.request("gripper", {{"action", "open"}, {"width", width}}, BridgeWait::Motion);
  account(reply, host_seconds() - t0);
}

RobotState BridgeRobot::state() {
  const json reply = link_.request("pose");
  RobotState s;
  s.base_from_flange = flange_of(reply, "pose");
  s.time_s = number_field(reply, "time", "pose", link_);
  if (const auto w = reply.find("width"); w != reply.end() && w->is_number()) s.gripper_width = w->get<double>();
  const auto m = reply.find("moving");
  s.moving = moving_ && m != reply.end() && m->is_boolean() && m->get<bool>();
  if (moving_ && !s.moving) wait_until_stopped();
  // Joints from the reported pose, on the branch the last plan chose.
  if (const auto q = planner_.solve(s.base_from_flange, joints_)) {
    s.joints = *q;
    if (!moving_) joints_ = *q;
  } else {
    s.joints = joints_;
  }
  return s;
}

Pose BridgeRobot::flange_at(double time_s) { return flange_of(link_.request("pose", {{"at", time_s}}), "pose"); }

bool BridgeRobot::stop() {
  for (int k = 0; k < link_.timeouts().stop_tries; ++k) {
    try {
      const json reply = link_.request("stop", json::object(), BridgeWait::Stop);
      const auto st = reply.find("stopped");
      if (st != reply.end() && st->is_boolean() && st->get<bool>()) {
        moving_ = false;
        return true;
      }
    } catch (const ConnectionError&) {
      return false;  // the link is gone: nothing can confirm the stop
    } catch (const RobotError&) {
      // no reply, or a garbled one: ask again until the tries are spent
    }
  }
  return false;
}

BridgeCamera::BridgeCamera(BridgeLink& link, double frame_period_s, const bool& laser_on)
    : link_(link), frame_period_s_(frame_period_s), laser_on_(laser_on) {}

Frame BridgeCamera::grab() {
  const json reply = link_.request("image");
  Frame f;
  f.time_s = number_field(reply, "time", "image", link_);
  cv::Mat img;
  if (const auto path = reply.find("path"); path != reply.end()) {
    if (!path->is_string() || path->get<std::string>().empty() || path->get<std::string>().size() > io::limits::kMaxPathBytes)
      throw ProtocolError("image", link_.last_state(), link_.name() + ": 'path' in the reply to image is not a file path");
    try {
      img = io::read_image_file(path->get<std::string>(), cv::IMREAD_UNCHANGED, "the bridge's image reply");
    } catch (const InputError& e) {
      throw ProtocolError("image", link_.last_state(), link_.name() + ": " + e.what());
    }
  } else {
    const json& inline_png = field(reply, "png_base64", "image", link_);
    const auto bytes = inline_png.is_string() ? decode_base64(inline_png.get<std::string>()) : std::nullopt;
    if (!bytes) throw ProtocolError("image", link_.last_state(), link_.name() + ": 'png_base64' is not base64");
    const auto size = png_header_size(*bytes);
    if (!size) throw ProtocolError("image", link_.last_state(), link_.name() + ": 'png_base64' is not a PNG image");
    if (size->width <= 0 || size->height <= 0 || size->width > io::limits::kMaxImageSide ||
        size->height > io::limits::kMaxImageSide ||
        std::int64_t(size->width) * size->height > io::limits::kMaxImagePixels)
      throw ProtocolError("image", link_.last_state(),
                          link_.name() + ": an inline image of " + std::to_string(size->width) + " x " +
                              std::to_string(size->height) + " pixels, over the image limits");
    std::string complaints;
    const auto png = io::decode_png(reinterpret_cast<const unsigned char*>(bytes->data()), bytes->size(),
                                    cv::IMREAD_UNCHANGED, complaints);
    // nullopt: an EXIF orientation, which a camera frame does not carry.
    if (!png || png->empty())
      throw ProtocolError("image", link_.last_state(),
                          link_.name() + ": the inline PNG does not decode" + (complaints.empty() ? "" : ": " + complaints));
    img = *png;
  }
  if (img.depth() != CV_8U || (img.channels() != 1 && img.channels() != 3 && img.channels() != 4))
    throw ProtocolError("image", link_.last_state(), link_.name() + ": a frame must be 8-bit gray or colour");
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  if (!laser_on_ && img.channels() == 3) cv::cvtColor(img, img, cv::COLOR_BGR2GRAY);
  if (laser_on_ && img.channels() == 1) cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
  f.image = img;
  return f;
}

void BridgeLaser::set(bool on) {
  link_.request("laser", {{"on", on}});
  on_ = on;
}

}  // namespace beamgrasp::robot
