// The engine's front door from C++: a capture's views and laser frames streamed through the model
// one at a time, as a rig delivers them while the arm moves (each is segmented, carved or
// triangulated when it arrives), then the grasp planned and printed in the robot's frame.
//   stream_and_plan CAPTURE
#include <cstdio>

#include "base/error.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/pipeline/plan_capture.hpp"
#include "io/capture_io.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: stream_and_plan CAPTURE\n");
    return 2;
  }
  try {
    // The capture's camera, workspace and poses; its laser frames are decoded one by one below.
    beamgrasp::io::ReadOptions read;
    read.decode_laser_frames = false;
    const beamgrasp::Capture capture = beamgrasp::io::read_capture(argv[1], read);

    beamgrasp::ModelStream stream(capture, beamgrasp::ModelSettings{});
    for (size_t i = 0; i < capture.views.size(); ++i) stream.add_view(i, capture.views[i]);
    if (capture.laser)
      for (size_t i = 0; i < capture.laser->frames.size(); ++i) {
        beamgrasp::View frame = capture.laser->frames[i];
        frame.image = beamgrasp::io::load_laser_frame(argv[1], capture, i);
        stream.add_laser_frame(i, frame);
      }
    beamgrasp::ModelResult model = stream.finish();  // the combination and the mesh: what is left after the last frame
    const std::size_t triangles = model.mesh.triangles.size();

    const beamgrasp::CapturePlan p =
        beamgrasp::plan_capture(capture, std::move(model), beamgrasp::Gripper{}, beamgrasp::PlanSettings{});
    if (p.plan.grasps.empty()) {
      std::printf("no grasp: %s\n", p.plan.reason.c_str());
      return 3;
    }
    const beamgrasp::Grasp& g = p.plan.grasps.front();
    const beamgrasp::Pose tool = capture.robot_from_world ? *capture.robot_from_world * g.world_from_tool : g.world_from_tool;
    std::printf("grasp width %.1f mm, %zu triangles; jaw tip at (%.1f, %.1f, %.1f) mm in the %s frame\n", g.width,
                triangles, tool(0, 3), tool(1, 3), tool(2, 3), capture.robot_from_world ? "robot's" : "world");
    return 0;
  } catch (const beamgrasp::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return int(e.exit_status());
  }
}
