// Where extra views could be taken from: silhouette views on a sphere of directions
// around the object, and laser sweeps with the wrist turned about the vertical so that the light
// plane sweeps along another heading. Poses only; whether the arm reaches them is the cycle's
// question (robot/cycle/extra_views.hpp), which of them pay is the engine's (engine/observe/next_views.hpp).
#pragma once

#include <string>
#include <vector>

#include "engine/observe/next_views.hpp"
#include "robot/acquisition_plan.hpp"

namespace beamgrasp::robot {

struct CandidateSpace {
  std::vector<double> elevations_deg{10, 20, 35, 50, 70};
  double azimuth_step_deg = 30.0;
  std::vector<double> ranges_mm{300.0};
  // Headings of the extra sweeps, degrees about the vertical from the plan's own sweep (along +x,
  // camera behind the stripe): 90 sweeps along +y, 180 along -x from the other side.
  std::vector<double> sweep_headings_deg{0, 45, 90, 135, 180, 225, 270, 315};
  // Rolls of the rig about the sweep's direction, degrees. The plan's light plane is vertical with
  // the laser above the stripe, so its light meets vertical faces at grazing incidence and lights
  // none of them; rolled, the light comes from the side and lights the faces turned towards it.
  std::vector<double> sweep_rolls_deg{-40, 0, 40};
  // mm between an extra sweep's frames (the arm sweeps at this per camera frame): twice the plan's.
  // An extra sweep is there to observe faces (a laser point within a beam of a facet observes it),
  // not to prove the space between sheets empty; at 2 mm two of them fit the 10 s budget.
  double sweep_spacing_mm = 2.0;
};

// The plan's sweep (laser_scan_pose) rolled by roll_deg about the sweep's line through `centre` on
// the table, then turned by heading_deg about the vertical through `centre`, over [-half_span,
// half_span] of the centre along the turned direction, one frame per plan.laser_spacing:
// camera_from_world per frame. Heading 0 and roll 0 is the plan's own sweep.
std::vector<Pose> turned_sweep(const AcquisitionPlan& plan, const Eigen::Vector3d& centre, double half_span,
                               double heading_deg, double roll_deg = 0.0);

// Every candidate of the space around `centre` (world; the object's centre at plan.target_height):
// views looking at the centre, sweeps over half_span either side of it.
std::vector<ViewCandidate> candidate_views(const AcquisitionPlan& plan, const Eigen::Vector3d& centre,
                                           double half_span, const CandidateSpace& space = {});

// Short sweeps over one pad of a grasp (the pads should rest on observed surface): the
// space's headings with its rolls but 0, each turned_sweep centred on the pad's contact `pad`
// (world) over [-half_span, half_span], kept when the middle frame's camera and light (at
// light_in_camera, the laser's origin) both face the pad's outward normal by at least facing_cos.
// A vertical face is lit only by a sweep rolled towards it; short, two of them (one per pad) fit
// the arm's budget where two whole-object sweeps do not.
std::vector<ViewCandidate> pad_sweeps(const AcquisitionPlan& plan, const Eigen::Vector3d& pad,
                                      const Eigen::Vector3d& normal, const Eigen::Vector3d& light_in_camera,
                                      double half_span, const std::string& name, const CandidateSpace& space = {},
                                      double facing_cos = 0.2);

}  // namespace beamgrasp::robot
