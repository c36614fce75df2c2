// The pick of III.B step 12, written once against the Rig interfaces: open, approach, grasp
// (straight line), close, check the jaw width against the plan, lift (straight line). An
// unreachable grasp, or one whose jaws stop at the wrong width (nothing between them, or not the
// planned surfaces), falls back to the next in the ranked list.
#pragma once

#include <string>
#include <vector>

#include "engine/grasp.hpp"
#include "robot/cycle/log.hpp"
#include "robot/interfaces.hpp"

namespace beamgrasp::robot {

struct PickSettings {
  double squeeze_mm = 2.0;          // close this far below the planned width
  double width_tolerance_mm = 3.0;  // a stop width further than this from the plan is a failed pick
  double approach_speed_mm_s = 50;  // the last straight-line move onto the object
  double lift_speed_mm_s = 50;
};

struct PickAttempt {
  int rank = 0;                     // in the planner's list, 0 best
  bool flipped = false;             // the jaws' 180-degree twin was used (joint 6 in range)
  std::string outcome;              // "held", or why not
  double planned_width = 0, measured_width = 0;
};

struct PickResult {
  bool held = false;                // the jaws closed at the planned width and stayed there at lift
  int rank = -1;                    // the grasp that held
  Pose world_from_tool = Pose::Identity();  // as commanded, of the grasp that held
  std::vector<PickAttempt> attempts;
  std::string reason;               // why nothing held
};

PickResult pick(Rig& rig, const std::vector<Grasp>& ranked, const Gripper& gripper, const PlanSettings& plan,
                const PickSettings& settings, CycleLog& log);

}  // namespace beamgrasp::robot
