// The pick judged by physics (MuJoCo): the true object, as convex parts, rests on the table under
// gravity; the open parallel jaws stand where the arm really put them; they close with a force
// limit, lift 100 mm, hold 1 s and shake. The object is held when it rose with the jaws and did
// not fall out of them (turning in them, under 25 mm, is reported as the slip, not a drop). A propped
// pose is kept where it stands until a jaw first touches it.
#pragma once

#include <string>

#include "engine/grasp/grasp.hpp"
#include "robot/sim/object_set.hpp"

namespace beamgrasp::sim {

struct PhysicsHoldSettings {
  double grip_force_n = 30.0;      // the gripper's force limit
  double friction = 0.5;           // Coulomb, jaws and table against the object
  double density_kg_m3 = 7850.0;   // steel
  double lift_mm = 100.0, lift_s = 1.0;
  double hold_s = 1.0;
  double shake_mm = 10.0, shake_hz = 3.0, shake_s = 1.0;  // the jaws' sideways shake after the hold
  double slip_limit_mm = 25.0;     // the object moved this far in the jaws (turning out of them): not held
  double timestep_s = 0.0005;
  int noslip_iterations = 0;       // MuJoCo's post-solve that removes the soft contacts' creep
};

struct PhysicsHold {
  bool held = false;
  double width_mm = 0;            // where the jaws stopped
  double rise_mm = 0;             // how far the object's centre rose
  double slip_mm = 0;             // how far it moved relative to the jaws after closing
  bool touched = false;           // a jaw touched the object while closing
  bool touching_at_end = false;   // a jaw touches it at the end (it is still between them)
  double width_at_end_mm = 0;     // where the jaws are at the end
  std::string detail;             // what happened, in words
};

// world_from_tool: the jaws' real pose when they closed (tool frame: origin at the jaw tip centre,
// z the approach, y the closing axis). Throws PipelineError if MuJoCo refuses the model.
PhysicsHold judge_hold_with_physics(const SimObject& object, const Pose& world_from_object, const Pose& world_from_tool,
                                    const Gripper& gripper, const PhysicsHoldSettings& settings);

// Several objects on the table, each at its pose (object mm).
struct PhysicsBody {
  const SimObject* object = nullptr;
  Pose world_from_object = Pose::Identity();
};

// The judge with several objects on the table: the jaws close on whatever is between them, and a
// pick can push, drag or knock the others.
struct SceneHold {
  PhysicsHold hold;              // of the object held, else of the one the jaws touched first
  int held = -1;                 // the body held (-1: none)
  std::vector<int> touched;      // the bodies a jaw touched when the jaws had closed
  std::vector<Pose> end_poses;   // every body's pose at the end (the held one in the jaws, lifted)
};
SceneHold judge_scene_hold_with_physics(const std::vector<PhysicsBody>& bodies, const Pose& world_from_tool,
                                        const Gripper& gripper, const PhysicsHoldSettings& settings);

// The bodies dropped where they stand and left to settle for `seconds` under gravity: their poses then.
std::vector<Pose> settle_with_physics(const std::vector<PhysicsBody>& bodies, double seconds = 0.5,
                                      const PhysicsHoldSettings& settings = {});

// The volume of a convex part's hull (mm^3), as the physics engine computes it.
double physics_part_volume(const ConvexPart& part);

}  // namespace beamgrasp::sim
