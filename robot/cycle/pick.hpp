// The pick of III.B step 12, written once against the Rig interfaces: open, approach, grasp
// (straight line), close with the force limit toward well under the planned width, judge where the
// jaws stopped against the planned width and its uncertainty, lift (straight line). An unreachable
// grasp, or one whose jaws stop at the wrong width (closed fully: nothing between them; or far from
// the plan: not the planned surfaces), falls back to the next in the ranked list.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/grasp/grasp.hpp"
#include "robot/cycle/log.hpp"
#include "robot/interfaces.hpp"

namespace beamgrasp::robot {

struct PickSettings {
  // The jaws close, force-limited, toward this far below the planned width, as a real gripper
  // closes until it stalls on the part: the stop width, not the command, says what is held. It is
  // well beyond any model error, so a model 2 mm too wide still closes on the part.
  double close_beyond_mm = 10.0;
  // A stop width further than this from the plan means the jaws are not on the planned surfaces.
  // The cycle sets it from the model's stated error (beam size, calibration), never under this.
  double width_tolerance_mm = 3.0;
  // How much further a stop may lie on the wide side. Registration error only ever narrows the
  // model: each view carves what its silhouette, misplaced, leaves out, and the views' cones
  // misaligned meet in less than the part, so a stop wider than planned is what a misregistered
  // model looks like, not a sign of other surfaces: at three times a real arm's errors held
  // grasps ran up to 7.5 mm wider than planned, never 2 mm narrower (docs/results.md, "The pick's
  // tolerance").
  double wider_allowance_mm = 4.5;
  // After the lift the jaws may stand this much closer (or wider) than where they stopped before
  // the part counts as slipped. A held part settles or turns a little in the jaws; one sliding out
  // lets them close on by several millimetres: in the physics judge's lifts held parts moved the
  // jaws up to 1.3 mm, parts that slid out 3.4 mm and more (docs/results.md, "The pick's
  // tolerance").
  double slip_width_mm = 1.5;
  double approach_speed_mm_s = 50;  // the last straight-line move onto the object
  double lift_speed_mm_s = 50;
};

struct PickAttempt {
  int rank = 0;                     // in the planner's list, 0 best
  bool flipped = false;             // the jaws' 180-degree twin was used (it plans, or it approaches sooner)
  std::string outcome;              // "held", or why not
  double planned_width = 0, measured_width = 0;
  double width_low = 0, width_high = 0;  // the stops accepted (pick_width_interval); 0, 0: never closed
};

struct PickResult {
  bool held = false;                // the jaws stopped on something near the planned width and stayed there at lift
  int rank = -1;                    // the grasp that held
  Pose world_from_tool = Pose::Identity();  // as commanded, of the grasp that held
  std::vector<PickAttempt> attempts;
  std::string reason;               // why nothing held
};

// The width uncertainty the pick allows a plan: the model's stated width error, at least
// settings.width_tolerance_mm and 1.5 beams (a beam's quantisation on each side, plus calibration).
// On the wide side the pick allows settings.wider_allowance_mm more.
double pick_width_tolerance(const PickSettings& settings, double beam_size_mm);

// The jaw stops the pick accepts for a grasp: from its width less the model's stated error and
// the hull's inward excess under both pads (Grasp::inward_excess), to its width plus the stated
// error and the wide side's allowance. A stop outside is not the planned surfaces.
struct WidthInterval {
  double low = 0, high = 0;
  bool contains(double w) const { return w >= low && w <= high; }
};
WidthInterval pick_width_interval(const Grasp& g, const PickSettings& settings);

// The flange pose of g's approach (grasp_waypoints' first) in each jaw order: as planned, then its
// 180-degree twin. The pick takes the quicker to reach.
std::vector<Pose> approach_flanges(const Rig& rig, const Grasp& g, const Gripper& gripper, const PlanSettings& plan);

// Each grasp is taken in the jaw order whose moves plan and whose approach is the quicker: the
// two orders hold the same part, and the one the planner listed may turn joint 6 half a circle.
// rest, when given, is a pose the arm reached the present one from (where the extra views began):
// a grasp whose approach is refused from here (a low view leaves the wrist where the joint move to
// the approach would pass the table) is tried again through rest.
PickResult pick(Rig& rig, const std::vector<Grasp>& ranked, const Gripper& gripper, const PlanSettings& plan,
                const PickSettings& settings, CycleLog& log, const std::optional<Joints>& rest = std::nullopt);

}  // namespace beamgrasp::robot
