// beamgrasp-controller-emulator: the RAPL-3-like controller (robot/serial/rapl.hpp) on a fresh
// pseudo-terminal, backed by the simulated arm. Prints the device path for `--robot serial:PATH`
// and serves until interrupted. Options: --heartbeat-ms N (default 1000), --speed MM_PER_S (250).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <pty.h>
#include <thread>
#include <unistd.h>

#include "robot/serial/rapl.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  using namespace beamgrasp::robot;
  RaplEmulator::Options options;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--heartbeat-ms") && i + 1 < argc) options.heartbeat = std::chrono::milliseconds(std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--speed") && i + 1 < argc) options.max_speed_mm_s = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: %s [--heartbeat-ms N] [--speed MM_PER_S]\n", argv[0]);
      return 2;
    }
  }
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
