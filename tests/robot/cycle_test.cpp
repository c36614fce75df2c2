// The whole cycle on the simulated workcell: acquisition through the Rig interfaces, modelling,
// planning and the pick, judged on the true object; recovery and the errors of a real arm.
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "robot/cycle/run_cycle.hpp"
#include "robot/sim/objects.hpp"
#include "robot/sim/workcell.hpp"

namespace beamgrasp {
namespace {

const robot::ArmKinematics& arm() {
  static const robot::ArmKinematics a(robot::default_arm_urdf(), "base", "flange");
  return a;
}

struct CycleRun {
  robot::CycleResult result;
  robot::CycleLog log;
  double motion_s = 0;
  bool truth_hold = false;
  std::string events;
};

CycleRun run_on(const TriangleMesh& object, sim::PoseKind pose, unsigned seed, const sim::SimErrors& errors = {}) {
  sim::WorkcellSettings ws;
  ws.errors = errors;
  sim::SimWorkcell cell(arm(), object, sim::object_pose(object, pose, seed), ws);
  robot::Calibration cal = cell.as_built.as_calibration();  // a perfect calibration (its own test)
  if (errors.hand_eye_mm > 0 || errors.hand_eye_deg > 0) {
    std::mt19937 rng(errors.seed * 31u + 7u);
    cal.flange_from_camera = cal.flange_from_camera * sim::random_pose_error(rng, errors.hand_eye_mm, errors.hand_eye_deg);
  }
  robot::Rig rig = cell.rig(cal);
  CycleRun run;
  robot::run_cycle(rig, robot::CycleSettings{}, run.log, run.result, [&] { return cell.camera.last_true_mask(); });
  run.motion_s = cell.robot.motion_seconds();
  run.truth_hold = cell.robot.last_hold().pass();
  for (const auto& e : run.log.events) run.events += e + "\n";
  return run;
}

TEST(Cycle, HexNutFlatIsPickedAndHeldOnTheTrueObject) {
  const CycleRun run = run_on(sim::make_hex_nut(), sim::PoseKind::Flat, 1);
  ASSERT_TRUE(run.result.pick.held) << run.result.pick.reason << "\n" << run.events;
  EXPECT_TRUE(run.truth_hold) << run.events;
  EXPECT_EQ(run.result.acquisition.capture.views.size(), 9u);
  EXPECT_GT(run.result.acquisition.capture.laser->frames.size(), 40u);
  // The jaws stopped at the planned width.
  const auto& a = run.result.pick.attempts.back();
  EXPECT_NEAR(a.measured_width, a.planned_width, 3.0);
  // Motion dominates the cycle and is of the paper's order (48 s for a whole experiment).
  EXPECT_GT(run.motion_s, 10.0);
  EXPECT_LT(run.motion_s, 60.0);
  std::printf("hex nut flat: motion %.1f s\n%s", run.motion_s, run.events.c_str());
}

}  // namespace
}  // namespace beamgrasp
