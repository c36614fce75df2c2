// beamgrasp-controller-emulator: the RAPL-3-like controller (robot/serial/rapl.hpp) on a fresh
// pseudo-terminal, backed by the simulated arm. Prints the device path for `--robot serial:PATH`
// and serves until interrupted. Options: --heartbeat-ms N (default 1000), --speed MM_PER_S (250), and
// --fault KIND [--fault-verb VERB] to inject a fault (tests: a controller that answers with binary bytes).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <pty.h>
#include <thread>
#include <unistd.h>

#include <memory>
#include <string>

#include "robot/motion.hpp"
#include "robot/serial/rapl.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/workcell.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  using namespace beamgrasp::robot;
  RaplEmulator::Options options;
  std::string object, pose = "flat";
  unsigned seed = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--heartbeat-ms") && i + 1 < argc) options.heartbeat = std::chrono::milliseconds(std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--speed") && i + 1 < argc) options.max_speed_mm_s = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--object") && i + 1 < argc) object = argv[++i];
    else if (!std::strcmp(argv[i], "--pose") && i + 1 < argc) pose = argv[++i];
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = unsigned(std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--fault-verb") && i + 1 < argc) options.fault_verb = argv[++i];
    else if (!std::strcmp(argv[i], "--fault") && i + 1 < argc) {
      const std::string f = argv[++i];
      using F = RaplEmulator::Fault;
      if (f == "noreply") options.fault = F::NoReply;
      else if (f == "garbled") options.fault = F::Garbled;
      else if (f == "error") options.fault = F::ErrorReply;
      else if (f == "disconnect") options.fault = F::DisconnectAfterAck;
      else if (f == "binary") options.fault = F::Binary;
      else {
        std::fprintf(stderr, "error: --fault: expected noreply, garbled, error, disconnect or binary\n");
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: %s [--heartbeat-ms N] [--speed MM_PER_S] [--object hexnut|bracket|MESH "
                           "[--pose flat|tilted|random] [--seed N]] [--fault noreply|garbled|error|disconnect|binary "
                           "[--fault-verb VERB]]\n", argv[0]);
      return 2;
    }
  }
  // The simulated arm and scene behind the controller.
  using namespace beamgrasp;
  const robot::ArmKinematics arm(robot::default_arm_urdf(), "base", "flange");
  TriangleMesh mesh;
  Pose world_from_object = Pose::Identity();
  if (!object.empty()) {
    try {
      mesh = sim::named_object(object);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return 1;
    }
    world_from_object = sim::object_pose(mesh, sim::pose_kind(pose), seed);
  }
  sim::WorkcellSettings ws;
  sim::SimWorkcell cell(arm, mesh, world_from_object, ws);
  robot::Joints joints = sim::home_joints(arm, cell.as_built.robot_from_world);
  options.home = robot::pose6_of(arm.forward(joints));
  options.backend.check_reach = [&](const Pose6& target) -> std::string {
    const auto q = cell.planner.solve(robot::pose_of(target), joints);
    if (!q) return "out of reach within the joint limits";
    joints = *q;
    return "";
  };
  options.backend.close_jaws = [&](const Pose6& at, double from, double to) {
    if (!cell.world.has_object()) return to;
    const Pose world_from_tool =
        rigid_inverse(cell.as_built.robot_from_world) * robot::pose_of(at) * cell.as_built.flange_from_tool;
    return cell.world.close_jaws(world_from_tool, ws.gripper, from, to).width;
  };
  int master = -1, slave = -1;
  char name[256] = {0};
  if (openpty(&master, &slave, name, nullptr, nullptr) != 0) {
    std::perror("openpty");
    return 1;
  }
  make_raw(master, 115200, "pty master");
  make_raw(slave, 115200, name);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::printf("%s\n", name);
  std::fflush(stdout);
  RaplEmulator emulator(std::make_unique<FdTransport>(master, true, "pty master"), options);
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::close(slave);
  return 0;
}
