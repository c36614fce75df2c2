// Models a capture and plans a grasp through the installed library alone: what another project
// writes after find_package(beamgrasp).
#include <cstdio>

#include "base/error.hpp"
#include "engine/pipeline/plan_capture.hpp"
#include "io/capture_io.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer CAPTURE\n");
    return 2;
  }
  try {
    const beamgrasp::Capture capture = beamgrasp::io::read_capture(argv[1]);
    // The README's example, as written there.
    const beamgrasp::CapturePlan p = beamgrasp::plan_capture(capture, beamgrasp::ModelSettings{},
                                                             beamgrasp::Gripper{}, beamgrasp::PlanSettings{});
    const beamgrasp::ModelResult& model = p.model;
    const beamgrasp::PlanResult& plan = p.plan;
    if (plan.grasps.empty()) {
      std::printf("no grasp: %s\n", plan.reason.c_str());
      return 3;
    }
    std::printf("grasp width %.1f mm, %zu triangles\n", plan.grasps.front().width, model.mesh.triangles.size());
    return 0;
  } catch (const beamgrasp::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return int(e.exit_status());
  }
}
