#include "robot/cycle/acquire.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include <Eigen/Geometry>

#include "engine/silhouette/centering.hpp"
#include "base/error.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "robot/cycle/camera_roll.hpp"
#include "robot/motion.hpp"
#include "robot/serial/robot_error.hpp"

namespace beamgrasp::robot {

namespace {

std::optional<Waypoint6> reachable_roll(const Rig& rig, Joints& q, const Pose& camera_from_world,
                                        const std::string& name, std::string* why) {
  return reachable_roll(rig.planner, rig.calibration, q, camera_from_world, name, why);
}

}  // namespace

std::optional<Waypoint6> reachable_roll(const MotionPlanner& planner, const Calibration& cal, Joints& q,
                                        const Pose& camera_from_world, const std::string& name, std::string* why) {
  std::optional<Waypoint6> reached;
  first_reachable_roll(camera_from_world, 0.0, {0.0, 90.0, -90.0, 180.0, 45.0, -45.0, 135.0, -135.0},
                       [&](const Pose& camera) {
                         const Waypoint6 w{name, flange_for_camera(cal, rigid_inverse(camera)), MotionKind::Joint};
                         q = planner.plan(q, w.base_from_flange, w.kind, w.name).path.back();
                         reached = w;
                       },
                       why);
  return reached;
}

double check_moves(const MotionPlanner& planner, const Joints& start, const std::vector<Waypoint6>& targets) {
  Joints q = start;
  double seconds = 0;
  for (const Waypoint6& w : targets) {
    const PlannedMotion m = planner.plan(q, w.base_from_flange, w.kind, w.name, w.speed_mm_s, w.jaw_opening);
    q = m.path.back();
    seconds += m.duration;
  }
  return seconds;
}

double check_moves(const Rig& rig, const Joints& start, const std::vector<Waypoint6>& targets) {
  return check_moves(rig.planner, start, targets);
}

namespace {

// The sweep over x_lo .. x_hi along +x, else along -x; throws the last MotionError when neither plans.
std::vector<Waypoint6> sweep_either_way(const MotionPlanner& planner, const Calibration& cal, const Joints& from_joints,
                                        const AcquisitionPlan& plan, const Eigen::Vector3d& centre, double x_lo,
                                        double x_hi, double speed, CycleLog* log) {
  std::vector<Waypoint6> sweep;
  for (int dir = 0; dir < 2; ++dir) {
    const double from = dir == 0 ? x_lo : x_hi, to = dir == 0 ? x_hi : x_lo;
    sweep = {{"laser sweep start", flange_for_camera(cal, rigid_inverse(laser_scan_pose(plan, from, centre.y()))),
              MotionKind::Joint},
             {"laser sweep", flange_for_camera(cal, rigid_inverse(laser_scan_pose(plan, to, centre.y()))),
              MotionKind::Straight, speed}};
    try {
      check_moves(planner, from_joints, sweep);
      break;
    } catch (const MotionError& e) {
      if (dir == 1) throw;
      if (log) log->event(std::string("laser sweep along +x refused (") + e.what() + "); sweeping along -x");
    }
  }
  return sweep;
}

}  // namespace

std::vector<Waypoint6> plan_sweep(const MotionPlanner& planner, const Calibration& cal, const Joints& from_joints,
                                  const AcquisitionPlan& plan, const Eigen::Vector3d& centre, double& x_lo, double& x_hi,
                                  double speed, CycleLog* log) {
  try {
    return sweep_either_way(planner, cal, from_joints, plan, centre, x_lo, x_hi, speed, log);
  } catch (const MotionError& whole) {
    // A long part off the table's centre puts one end of the sweep beyond the arm's reach at the
    // scan height (the camera stands scan_offset past the stripe). Shorten the span from one end,
    // then the other, a step at a time, to at most half of it: the part past the shortened end is
    // modelled from its silhouettes alone.
    constexpr double kStepMm = 5.0;
    const double span = x_hi - x_lo;
    for (double cut = kStepMm; cut <= span / 2; cut += kStepMm)
      for (int end = 0; end < 2; ++end) {
        const double lo = end == 0 ? x_lo : x_lo + cut, hi = end == 0 ? x_hi - cut : x_hi;
        try {
          std::vector<Waypoint6> sweep = sweep_either_way(planner, cal, from_joints, plan, centre, lo, hi, speed, nullptr);
          if (log)
            log->event("laser sweep over " + std::to_string(int(std::lround(span))) + " mm refused (" + whole.what() +
                       "); sweeping " + std::to_string(int(std::lround(hi - lo))) + " mm, without the " +
                       std::to_string(int(std::lround(cut))) + " mm at its " + (end == 0 ? "+x" : "-x") + " end");
          x_lo = lo;
          x_hi = hi;
          return sweep;
        } catch (const MotionError&) {
        }
      }
    throw;
  }
}

void sweep_span(const AcquisitionPlan& plan, const Eigen::Vector3d& centre, double found_lo, double found_hi,
                double& lo, double& hi) {
  const Workspace ws = workspace_around(plan, centre);
  lo = std::max(found_lo, ws.min.x());
  hi = std::min(found_hi, ws.max.x());
}

namespace {

std::vector<Waypoint6> plan_sweep(const Rig& rig, const AcquisitionPlan& plan, const Eigen::Vector3d& centre,
                                  double& x_lo, double& x_hi, double speed, CycleLog* log) {
  return plan_sweep(rig.planner, rig.calibration, rig.robot.state().joints, plan, centre, x_lo, x_hi, speed, log);
}

}  // namespace

namespace {

// Where the object is, and the laser sweep's extent along x, as the stages find them.
struct Aim {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double x_lo = 0, x_hi = 0;
};

void sweep_span(const AcquisitionPlan& plan, const Aim& aim, double& lo, double& hi) {
  sweep_span(plan, aim.centre, aim.x_lo, aim.x_hi, lo, hi);
}

double sweep_speed(const Rig& rig, const AcquireSettings& s) {
  return s.sweep_speed_mm_s > 0 ? s.sweep_speed_mm_s : s.plan.laser_spacing / rig.camera.frame_period_s();
}

// II.C: the overview from above and the object's centre (mean of the edge points).
Aim overview_and_centre(Rig& rig, const AcquisitionPlan& plan, CycleLog& log, Capture& c) {
  StageTimer timer(log, "overview", &rig.robot);
  Joints q = rig.robot.state().joints;
  std::string why;
  const auto target = reachable_roll(rig, q, overview_pose(plan), "overview", &why);
  if (!target) throw MotionError("overview", "before any motion", "unreachable at every roll: " + why);
  rig.robot.move(target->base_from_flange, MotionKind::Joint, "overview");
  const Frame f = rig.camera.grab();
  View v;
  v.image_file = "overview.png";
  v.image = f.image;
  v.camera_from_world = rig.camera_from_world(rig.robot.flange_at(f.time_s));
  const auto est = find_object_centre(v.image, c.camera, v.camera_from_world);
  if (!est) throw PipelineError("overview: no object edges found on the table (is the object under the camera?)");
  Aim aim;
  aim.centre = est->centre;
  aim.x_lo = est->min_xy.x() - plan.laser_margin;
  aim.x_hi = est->max_xy.x() + plan.laser_margin;
  c.overview = std::move(v);
  log.event("centred over (" + std::to_string(int(std::lround(aim.centre.x()))) + ", " +
            std::to_string(int(std::lround(aim.centre.y()))) + ") mm");
  return aim;
}

// II.D: the nine views, each at the planned roll or the nearest reachable one, all planned before
// the first moves; re-centred (and started again) when the top view's silhouette touches the
// image border.
void take_silhouette_views(Rig& rig, const AcquireSettings& s, CycleLog& log, Aim& aim, Acquisition& out,
                      const std::function<cv::Mat()>& true_mask) {
  const AcquisitionPlan& plan = s.plan;
  Capture& c = out.capture;
  for (;;) {
    StageTimer timer(log, out.recentred ? "views (re-centred)" : "views", &rig.robot);
    c.views.clear();
    out.true_masks.clear();
    const std::vector<Pose> cameras = view_poses(plan, aim.centre);
    Joints q = rig.robot.state().joints;
    std::vector<Waypoint6> moves;
    for (size_t i = 0; i < cameras.size(); ++i) {
      const std::string name = "view " + std::to_string(i);
      std::string why;
      auto w = reachable_roll(rig, q, cameras[i], name, &why);
      for (double range = plan.view_range; !w && s.nearer_views && i > 0 && range >= 299.0; range *= 0.9)
        for (double el = plan.elevation_deg; !w && el <= 85.0; el += 5.0) {
          std::string ignored;
          w = reachable_roll(rig, q, circle_view_pose(plan, aim.centre, i - 1, el, std::max(range, 300.0)), name, &ignored);
          if (w) {
            char b[160];
            std::snprintf(b, sizeof b, "%s: out of reach as planned; taken from %.0f mm at %.0f degrees elevation",
                          name.c_str(), std::max(range, 300.0), el);
            log.event(b);
          }
        }
      if (!w) throw MotionError(name, "before any view motion", "unreachable at every roll: " + why);
      moves.push_back(*w);
    }
    bool recentre = false;
    for (size_t i = 0; i < moves.size(); ++i) {
      rig.robot.move(moves[i].base_from_flange, MotionKind::Joint, moves[i].name);
      const Frame f = rig.camera.grab();
      View v;
      v.image = f.image;
      v.camera_from_world = rig.camera_from_world(rig.robot.flange_at(f.time_s));
      if (true_mask) out.true_masks.push_back(true_mask());
      if (i == 0) {
        // The top view sees the whole footprint: a silhouette cut by the border means the centre is
        // off (or the object is large); move over its middle and start the views again.
        const Silhouette sil = extract_silhouette(v.image, SilhouetteSettings{}, "view 0");
        if (sil.touches_border && out.recentred < s.max_recentre) {
          if (const auto est = find_object_centre(v.image, c.camera, v.camera_from_world)) {
            aim.centre = est->centre;
            aim.x_lo = std::min(aim.x_lo, est->min_xy.x() - plan.laser_margin);
            aim.x_hi = std::max(aim.x_hi, est->max_xy.x() + plan.laser_margin);
            ++out.recentred;
            log.event("the top view's silhouette touches the image border: re-centring over (" +
                      std::to_string(int(std::lround(aim.centre.x()))) + ", " +
                      std::to_string(int(std::lround(aim.centre.y()))) + ") mm");
            recentre = true;
            break;
          }
        }
      }
      c.views.push_back(std::move(v));
      log.event("view " + std::to_string(i + 1) + "/" + std::to_string(moves.size()));
    }
    if (!recentre) return;
  }
}

// II.F: one straight-line sweep with the laser on, frames grabbed as the arm moves.
void laser_sweep(Rig& rig, const AcquireSettings& s, CycleLog& log, const Aim& aim, Capture& c) {
  StageTimer timer(log, "laser sweep", &rig.robot);
  const AcquisitionPlan& plan = s.plan;
  const Calibration& cal = rig.calibration;
  c.laser.emplace();  // the capture's laser block (robot::LineLaser is the device)
  beamgrasp::Laser& laser = *c.laser;
  laser.plane_in_camera = cal.laser_plane_in_camera;
  laser.origin_in_camera = cal.laser_origin_in_camera;
  const double speed = sweep_speed(rig, s);
  double x_lo, x_hi;
  sweep_span(plan, aim, x_lo, x_hi);
  const std::vector<Waypoint6> sweep = plan_sweep(rig, plan, aim.centre, x_lo, x_hi, speed, &log);
  rig.robot.move(sweep[0].base_from_flange, sweep[0].kind, sweep[0].name);
  rig.laser.set(true);
  rig.robot.move(sweep[1].base_from_flange, sweep[1].kind, sweep[1].name, speed, false);
  try {
    do {
      const Frame f = rig.camera.grab();
      View v;
      v.image = f.image;
      v.camera_from_world = rig.camera_from_world(rig.robot.flange_at(f.time_s));
      laser.frames.push_back(std::move(v));
    } while (rig.robot.state().moving);
  } catch (...) {
    rig.laser.set(false);
    throw;
  }
  rig.laser.set(false);
  log.event("laser sweep: " + std::to_string(laser.frames.size()) + " frames over " +
            std::to_string(int(std::lround(x_hi - x_lo))) + " mm at " + std::to_string(int(std::lround(speed))) +
            " mm/s");
}

}  // namespace

void acquire(Rig& rig, const AcquireSettings& s, CycleLog& log, Acquisition& out,
             const std::function<cv::Mat()>& true_mask) {
  out = Acquisition{};
  Capture& c = out.capture;
  c.camera = rig.calibration.camera;
  c.robot_from_world = rig.calibration.robot_from_world;
  Aim aim = overview_and_centre(rig, s.plan, log, c);
  {
    // The sweep for this centre must plan before the views move (checked again if re-centred).
    double lo, hi;
    sweep_span(s.plan, aim, lo, hi);
    plan_sweep(rig, s.plan, aim.centre, lo, hi, sweep_speed(rig, s), nullptr);
  }
  take_silhouette_views(rig, s, log, aim, out, true_mask);
  out.centre = aim.centre;
  c.workspace = workspace_around(s.plan, aim.centre);
  laser_sweep(rig, s, log, aim, c);
}

}  // namespace beamgrasp::robot
