// A planned grasp checked on the true object (synthetic captures): Embree rays from the jaw pads
// along the closing axis find where each jaw really touches.
#pragma once

#include <string>

#include "engine/grasp/grasp.hpp"
#include "engine/core/mesh.hpp"

namespace beamgrasp {

struct GraspTruthCheck {
  bool both_touch = false;       // each closing jaw meets the true object within the opening
  bool force_closure = false;    // the true contact normals hold the line between the contacts
  double true_width = 0;         // mm between the true contacts along the closing axis
  bool within_opening = false;
  bool clears_table = false;     // the open fingers at the grasp stay above z = 0
  double lowest_finger_mm = 0;   // the open fingers' lowest corner at the grasp, mm above z = 0
  bool pass() const { return both_touch && force_closure && within_opening && clears_table; }
};

// "held" or the checks that failed ("no force closure, fingers below the table"), for messages.
std::string describe(const GraspTruthCheck& c);

GraspTruthCheck check_grasp_on_truth(const Grasp& g, const Gripper& gripper, const TriangleMesh& truth_in_world,
                                     double friction);

}  // namespace beamgrasp
