// The whole cycle on the simulated workcell: acquisition through the Rig interfaces, modelling,
// planning and the pick, judged on the true object; recovery and the errors of a real arm.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <opencv2/imgproc.hpp>

#include "eval/grasp_eval.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "robot/cycle/run_cycle.hpp"
#include "robot/serial/robot_error.hpp"
#include "robot/sim/object_set.hpp"
#include "robot/sim/object_meshes.hpp"
#include "robot/sim/physics_hold.hpp"
#include "robot/sim/workcell.hpp"
#include "robot/cycle/camera_roll.hpp"
#include "robot/cycle/extra_views.hpp"
#include "robot/view_candidates.hpp"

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
  std::string truth_check;  // describe(GraspTruthCheck)
  std::string events;
};

CycleRun run_on(const TriangleMesh& object, sim::PoseKind pose, unsigned seed, const sim::SimErrors& errors = {},
                CarveMethod carve = kDefaultCarve) {
  sim::WorkcellSettings ws;
  ws.errors = errors;
  ws.render.seed = seed;  // the sensor noise: the propped pose is the same for every seed
  sim::SimWorkcell cell(arm(), object, sim::object_pose(object, pose, seed), ws);
  robot::Calibration cal = cell.as_built.as_calibration();  // a perfect calibration (its own test)
  if (errors.hand_eye_mm > 0 || errors.hand_eye_deg > 0) {
    std::mt19937 rng(errors.seed * 31u + 7u);
    cal.flange_from_camera = cal.flange_from_camera * sim::random_pose_error(rng, errors.hand_eye_mm, errors.hand_eye_deg);
  }
  robot::Rig rig = cell.rig(cal);
  CycleRun run;
  robot::CycleSettings settings;
  settings.model.carve.method = carve;
  robot::run_cycle(rig, settings, run.log, run.result, [&] { return cell.camera.last_true_mask(); });
  run.motion_s = cell.robot.motion_seconds();
  run.truth_hold = cell.robot.last_hold().pass();
  run.truth_check = describe(cell.robot.last_hold());
  for (const auto& e : run.log.events) run.events += e + "\n";
  return run;
}

// The levels a real arm and rig have: the F3's repeatability is +-0.05 mm; a good hand-eye
// calibration is within 0.5 mm and 0.1 degree (this project's calibration test asks that); frame
// time stamps from a USB camera are off by a few milliseconds.
sim::SimErrors real_arm_errors(unsigned seed) {
  sim::SimErrors e;
  e.pose_mm = 0.1;
  e.pose_deg = 0.05;
  e.hand_eye_mm = 0.5;
  e.hand_eye_deg = 0.1;
  e.laser_timing_ms = 5.0;
  e.seed = seed;
  return e;
}

// The silhouette views the extra views could take (not the sweeps: rendering their frames is
// slow) that the arm reaches from the rest pose the acquisition ends at.
std::vector<ViewCandidate> reachable_views(const TriangleMesh& object, const Pose& world_from_object) {
  sim::SimWorkcell cell(arm(), object, world_from_object, sim::WorkcellSettings{});
  const robot::Rig rig = cell.rig(cell.as_built.as_calibration());
  std::vector<ViewCandidate> views;
  for (ViewCandidate& v : robot::reachable_candidates(
           rig, rig.robot.state().joints,
           robot::candidate_views(robot::arm_acquisition_plan(), Eigen::Vector3d::Zero(), 40.0), 20.0))
    if (v.kind == ViewCandidate::Kind::Silhouette) views.push_back(std::move(v));
  return views;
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

TEST(Cycle, TiltedBracketIsPickedAndHeld) {
  // A rate, not one case: three seeds of the propped bracket (the pose is fixed; the sensor noise
  // differs), at least two held on the true object (the evaluation grid measures the rate
  // properly; this keeps CI short).
  int held = 0;
  std::string log;
  for (unsigned seed : {1u, 2u, 3u}) {
    const CycleRun run = run_on(sim::make_bracket(), sim::PoseKind::Tilted, seed);
    held += run.result.pick.held && run.truth_hold;
    log += "seed " + std::to_string(seed) + ": " + (run.truth_hold ? "held" : "not held: " + run.result.pick.reason) + "\n";
  }
  std::printf("%s", log.c_str());
  EXPECT_GE(held, 2) << log;
}

// The low tilted bar (engine: ALowTiltedBarIsApproachedWithTheJawsOpenedOnlySoFar) through the
// whole cycle at a real arm's errors: the arm's motion checks take the fingers where the jaws
// stand, so the approach with the jaws opened only so far plans, and the bar is held.
// Three seeds of the sensor noise and the arm's errors (the propped pose is the same), all held:
// the truth's rays once judged two of six of these holds "no force closure" where the physics
// judge held them all (eval/grasp_eval.cpp says why).
TEST(Cycle, ALowTiltedBarIsPickedWithTheJawsOpenedOnlySoFar) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const CycleRun run = run_on(sim::make_box(70, 12, 12), sim::PoseKind::Tilted, seed, real_arm_errors(seed));
    ASSERT_FALSE(run.result.plan.grasps.empty()) << run.events;
    EXPECT_LT(run.result.plan.grasps.front().approach_opening, Gripper{}.max_opening) << "seed " << seed;
    EXPECT_TRUE(run.result.pick.held) << "seed " << seed << ": " << run.result.pick.reason << "\n" << run.events;
    EXPECT_TRUE(run.truth_hold) << "seed " << seed << ": " << run.truth_check << "\n" << run.events;
  }
}

TEST(Cycle, StillPicksWithTheErrorsOfARealArm) {
  const CycleRun run = run_on(sim::make_hex_nut(), sim::PoseKind::Flat, 1, real_arm_errors(3));
  ASSERT_TRUE(run.result.pick.held) << run.result.pick.reason << "\n" << run.events;
  EXPECT_TRUE(run.truth_hold) << run.events;
}

// A camera whose first frame (the overview) is shifted, as a glare or a wrong edge would bias the
// centering: the top view's silhouette then runs off the image, and the cycle re-centres on it.
class BiasedOverviewCamera : public robot::Camera {
 public:
  explicit BiasedOverviewCamera(robot::Camera& inner) : inner_(inner) {}
  robot::Frame grab() override {
    robot::Frame f = inner_.grab();
    if (frames_++ == 0) {
      const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 0, 0, 1, -205);
      cv::Mat moved;
      cv::warpAffine(f.image, moved, shift, f.image.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
      f.image = moved;
    }
    return f;
  }
  double frame_period_s() const override { return inner_.frame_period_s(); }

 private:
  robot::Camera& inner_;
  int frames_ = 0;
};

TEST(Cycle, ASilhouetteCutByTheImageBorderTriggersRecentering) {
  sim::WorkcellSettings ws;
  const TriangleMesh nut = sim::make_hex_nut();
  sim::SimWorkcell cell(arm(), nut, sim::object_pose(nut, sim::PoseKind::Flat, 1), ws);
  BiasedOverviewCamera camera(cell.camera);
  robot::Rig rig{cell.robot, camera, cell.laser, cell.planner, cell.as_built.as_calibration()};
  robot::CycleLog log;
  robot::Acquisition acq;
  robot::acquire(rig, robot::AcquireSettings{robot::arm_acquisition_plan()}, log, acq);
  EXPECT_EQ(acq.recentred, 1);
  EXPECT_LT(acq.centre.head<2>().norm(), 3.0) << "re-centred at " << acq.centre.transpose();
  ASSERT_EQ(acq.capture.views.size(), 9u);
  const Silhouette top = extract_silhouette(acq.capture.views[0].image, SilhouetteSettings{}, "top");
  EXPECT_FALSE(top.touches_border);
}

// Grasps picked in rank order on the flat nut (seed 1) in a fresh workcell, calibrated as built:
// what the pick says, and whether the physics judge agrees the nut is held.
struct PickOnTheNut {
  robot::PickResult result;
  bool truth_holds = false;
};
PickOnTheNut pick_on_the_flat_nut(const std::vector<Grasp>& ranked, sim::SimRobot::LiftJudge lift_judge = {}) {
  sim::WorkcellSettings ws;
  const TriangleMesh nut = sim::make_hex_nut();
  sim::SimWorkcell cell(arm(), nut, sim::object_pose(nut, sim::PoseKind::Flat, 1), ws);
  cell.robot.set_lift_judge(std::move(lift_judge));
  robot::Rig rig = cell.rig(cell.as_built.as_calibration());
  robot::CycleLog log;
  const robot::CycleSettings cs;
  PickOnTheNut out;
  out.result = robot::pick(rig, ranked, cs.gripper, cs.plan, cs.pick, log);
  out.truth_holds = cell.robot.last_hold().pass();
  return out;
}

TEST(Cycle, AFailedGraspFallsBackToTheNextInTheRankedList) {
  // The first grasp is the planner's best moved 50 mm off the object: the jaws close on nothing,
  // the width check fails it, the arm backs off and the next one holds.
  static const CycleRun planned = run_on(sim::make_hex_nut(), sim::PoseKind::Flat, 1);
  ASSERT_FALSE(planned.result.plan.grasps.empty());
  Grasp empty = planned.result.plan.grasps.front();
  empty.world_from_tool(0, 3) += 50.0;
  const PickOnTheNut p = pick_on_the_flat_nut({empty, planned.result.plan.grasps.front()});
  const robot::PickResult& r = p.result;
  ASSERT_EQ(r.attempts.size(), 2u);
  EXPECT_NE(r.attempts[0].outcome.find("nothing between the jaws"), std::string::npos) << r.attempts[0].outcome;
  EXPECT_TRUE(r.held);
  EXPECT_EQ(r.rank, 1);
  EXPECT_TRUE(p.truth_holds);
}

TEST(Cycle, APartLeftBehindAtTheLiftIsSeenByTheWidthAndTheNextGraspIsTried) {
  // The simulated gripper closes on when the part stays behind as the jaws lift (as a
  // force-limited one does), so the cycle's width check after its lift sees the slip. Here the
  // lift judge says the first grasp loses the nut and the second keeps it: the first attempt is
  // a slip, the arm lets go and backs off, and the second holds. Without the judge the first
  // grasp reads as held.
  static const CycleRun planned = run_on(sim::make_hex_nut(), sim::PoseKind::Flat, 1);
  ASSERT_FALSE(planned.result.plan.grasps.empty());
  const Grasp g = planned.result.plan.grasps.front();
  int lifts = 0;
  const PickOnTheNut p = pick_on_the_flat_nut({g, g}, [&lifts](const Pose&) -> std::optional<double> {
    return lifts++ == 0 ? std::nullopt : std::optional<double>(0.0);
  });
  const robot::PickResult& r = p.result;
  ASSERT_EQ(r.attempts.size(), 2u);
  EXPECT_NE(r.attempts[0].outcome.find("slipped during the lift"), std::string::npos) << r.attempts[0].outcome;
  EXPECT_TRUE(r.held);
  EXPECT_EQ(r.rank, 1);
  EXPECT_EQ(lifts, 2);
  const PickOnTheNut unjudged = pick_on_the_flat_nut({g, g});
  EXPECT_EQ(unjudged.result.attempts.size(), 1u);
  EXPECT_TRUE(unjudged.result.held);
  // A part that only settles in the jaws (1 mm, under PickSettings::slip_width_mm) is held.
  const PickOnTheNut settled = pick_on_the_flat_nut({g, g}, [](const Pose&) -> std::optional<double> { return 1.0; });
  EXPECT_EQ(settled.result.attempts.size(), 1u);
  EXPECT_TRUE(settled.result.held);
}

TEST(Cycle, ThePhysicsLiftKeepsAGoodGraspOnTheNut) {
  // The physics judge of the lift alone (what run_sim_cycle gives the simulated gripper) on the
  // planner's best grasp of the flat nut: the nut comes up, the jaws barely move, the pick holds
  // at the first try.
  static const CycleRun planned = run_on(sim::make_hex_nut(), sim::PoseKind::Flat, 1);
  ASSERT_FALSE(planned.result.plan.grasps.empty());
  const sim::SimObject nut = sim::sim_object("hexnut");
  const Pose world_from_nut = sim::object_pose(nut.mesh, sim::PoseKind::Flat, 1);
  sim::PhysicsHoldSettings lift_only;
  lift_only.hold_s = 0;
  lift_only.shake_s = 0;
  std::optional<double> closing;
  const PickOnTheNut p = pick_on_the_flat_nut({planned.result.plan.grasps.front()}, [&](const Pose& world_from_tool) {
    const sim::PhysicsHold ph = sim::judge_hold_with_physics(nut, world_from_nut, world_from_tool, Gripper{}, lift_only);
    closing = ph.touched && ph.touching_at_end ? std::optional<double>(ph.width_mm - ph.width_at_end_mm) : std::nullopt;
    return closing;
  });
  ASSERT_TRUE(closing.has_value()) << "the physics lost the nut at the lift";
  EXPECT_LT(std::abs(*closing), 0.5);
  ASSERT_EQ(p.result.attempts.size(), 1u) << p.result.attempts[0].outcome;
  EXPECT_TRUE(p.result.held);
}

// After the extra views the arm may stand where the joint move to the approach would take the wrist
// past the table (a low view). The pick then goes back through where the extra views began, and
// holds; without that pose it calls the grasp unreachable.
TEST(Cycle, AnApproachRefusedFromALowViewGoesThroughRest) {
  // The case needs a grasp whose direct approach some low view refuses: the one planned on the
  // lattice carve's model of the flat nut is such a grasp (the contour carve's, 1.6 mm wider and
  // turned otherwise, is reached from every view). What is tested is the pick's way in, not the model.
  static const CycleRun planned = run_on(sim::make_hex_nut(), sim::PoseKind::Flat, 1, {}, CarveMethod::Lattice);
  ASSERT_FALSE(planned.result.plan.grasps.empty());
  const std::vector<Grasp> ranked{planned.result.plan.grasps.front()};
  const TriangleMesh nut = sim::make_hex_nut();
  const Pose world_from_nut = sim::object_pose(nut, sim::PoseKind::Flat, 1);
  const robot::CycleSettings cs;
  sim::WorkcellSettings ws;
  // Each view the extra views could take, flown as the cycle flies it.
  const std::vector<ViewCandidate> views = reachable_views(nut, world_from_nut);
  int refused = 0;
  for (const ViewCandidate& v : views) {
    auto fly = [&](robot::Rig& rig) {
      robot::CycleLog flight;
      robot::Acquisition acq;
      acq.capture = planned.result.acquisition.capture;
      robot::take_extra_views(rig, {v}, 20.0, flight, acq);
    };
    sim::SimWorkcell cell(arm(), nut, world_from_nut, ws);
    robot::Rig rig = cell.rig(cell.as_built.as_calibration());
    fly(rig);
    robot::CycleLog log;
    const robot::PickResult direct = robot::pick(rig, ranked, cs.gripper, cs.plan, cs.pick, log);
    if (direct.held || direct.attempts.empty() || direct.attempts[0].outcome.rfind("unreachable", 0) != 0) continue;
    ++refused;
    // The same flight and grasp, with the rest pose given.
    sim::SimWorkcell again(arm(), nut, world_from_nut, ws);
    robot::Rig rig2 = again.rig(again.as_built.as_calibration());
    const robot::Joints rest = rig2.robot.state().joints;
    fly(rig2);
    robot::CycleLog log2;
    const robot::PickResult through = robot::pick(rig2, ranked, cs.gripper, cs.plan, cs.pick, log2, rest);
    EXPECT_TRUE(through.held) << v.name << ": " << (through.attempts.empty() ? "" : through.attempts[0].outcome);
    EXPECT_TRUE(again.robot.last_hold().pass()) << v.name;
    bool said = false;
    for (const std::string& e : log2.events) said |= e.find("going through rest") != std::string::npos;
    EXPECT_TRUE(said) << v.name;
    if (refused >= 2) break;
  }
  std::printf("%zu reachable views, %d of those flown refused the direct approach\n", views.size(), refused);
  EXPECT_GE(refused, 1) << "no view refuses the direct approach: the case this test is for is gone";
}

// A view is the same image at any roll about its optical axis, and the arm reaches some rolls
// much sooner than others. Each reachable view is taken at the roll (of 0, 90, -90, 180 degrees)
// whose joint move from the rest pose is the quickest of those the arm holds clear of the table;
// flown there and back, that saves time against the unrolled view wherever the two differ.
TEST(Cycle, AnExtraViewIsTakenAtTheRollTheArmReachesSoonest) {
  const TriangleMesh nut = sim::make_hex_nut();
  const Pose world_from_nut = sim::object_pose(nut, sim::PoseKind::Flat, 1);
  sim::SimWorkcell cell(arm(), nut, world_from_nut, sim::WorkcellSettings{});
  const robot::Rig rig = cell.rig(cell.as_built.as_calibration());
  const robot::Joints rest = rig.robot.state().joints;
  std::vector<ViewCandidate> candidates;
  for (ViewCandidate& v : robot::candidate_views(robot::arm_acquisition_plan(), Eigen::Vector3d::Zero(), 40.0))
    if (v.kind == ViewCandidate::Kind::Silhouette) candidates.push_back(std::move(v));
  const std::vector<ViewCandidate> reached = robot::reachable_candidates(rig, rest, candidates, 20.0);
  ASSERT_GE(reached.size(), 10u);
  int rolled = 0;
  double most_saved_s = 0;
  for (const ViewCandidate& v : reached) {
    const auto c = std::find_if(candidates.begin(), candidates.end(), [&](const ViewCandidate& x) { return x.name == v.name; });
    ASSERT_NE(c, candidates.end()) << v.name;
    double quickest = 1e30, at_roll_0 = -1;
    Pose best = Pose::Identity();
    for (double roll : {0.0, 90.0, -90.0, 180.0}) {
      const Pose camera = robot::rolled_about_optical_axis(c->poses.front(), roll);
      const auto q = rig.planner.solve(rig.flange_for_camera(rigid_inverse(camera)), rest, 0);
      if (!q || !rig.planner.clear_of_table(*q)) continue;
      const double s = robot::joint_move_seconds(rig.planner.limits(), rest, *q);
      if (roll == 0.0) at_roll_0 = s;
      if (s < quickest) quickest = s, best = camera;
    }
    ASSERT_LT(quickest, 1e30) << v.name << " is reached at no roll";
    EXPECT_LT((v.poses.front() - best).norm(), 1e-9) << v.name << " is not at its quickest roll";
    if ((v.poses.front() - c->poses.front()).norm() < 1e-9 || at_roll_0 < 0) continue;
    ++rolled;
    ViewCandidate unrolled = *c;
    const double as_taken = robot::extra_views_motion_s(rig, rest, {v}, 20.0);
    const double unrolled_s = robot::extra_views_motion_s(rig, rest, {unrolled}, 20.0);
    most_saved_s = std::max(most_saved_s, unrolled_s - as_taken);
  }
  std::printf("%zu reachable views, %d taken rolled where the unrolled one is reached too; at most %.2f s saved\n",
              reached.size(), rolled, most_saved_s);
  EXPECT_GE(rolled, 3) << "every view is quickest unrolled: the case this test is for is gone";
  EXPECT_GT(most_saved_s, 0.5);
}

// The fixed plan's grasps the pick falls back on after a re-plan: a grasp the re-plan already holds
// (the same tip, axes and width, or its jaw-flipped twin) is not tried twice; a moved one is.
TEST(Cycle, FallbackGraspsSkipWhatTheReplanAlreadyTries) {
  static const CycleRun planned = run_on(sim::make_hex_nut(), sim::PoseKind::Flat, 1);
  ASSERT_GE(planned.result.plan.grasps.size(), 2u);
  const Grasp& a = planned.result.plan.grasps[0];
  Grasp twin = a;
  twin.world_from_tool = robot::jaw_flipped(a.world_from_tool);
  twin.world_from_tool(0, 3) += 0.5;
  Grasp moved = a;
  moved.world_from_tool(1, 3) += 3.0;
  Grasp wider = a;
  wider.width += 2.0;
  const std::vector<Grasp> left = robot::grasps_not_in({a, twin, moved, wider}, {a});
  ASSERT_EQ(left.size(), 2u);
  EXPECT_DOUBLE_EQ(left[0].world_from_tool(1, 3), moved.world_from_tool(1, 3));
  EXPECT_DOUBLE_EQ(left[1].width, wider.width);
  EXPECT_EQ(robot::grasps_not_in(planned.result.plan.grasps, planned.result.plan.grasps).size(), 0u);
}

// The pick takes each grasp in the jaw order whose approach is the quicker (the planner lists one
// of the two at random with respect to joint 6), and the extra views are priced as that pick flies
// them: the arm time a view adds, flown and then picked, is what extra_views_motion_s said; priced
// for more grasps than the one picked, it says no less.
TEST(Cycle, ThePickTakesTheQuickerJawOrderAndExtraViewsCostWhatWasPriced) {
  static const CycleRun planned = run_on(sim::make_hex_nut(), sim::PoseKind::Flat, 1);
  ASSERT_FALSE(planned.result.plan.grasps.empty());
  const Grasp& best = planned.result.plan.grasps.front();
  const std::vector<Grasp> ranked{best};
  const TriangleMesh nut = sim::make_hex_nut();
  const Pose world_from_nut = sim::object_pose(nut, sim::PoseKind::Flat, 1);
  const robot::CycleSettings cs;
  const sim::WorkcellSettings ws;
  auto approaches = [&](const robot::Rig& rig) { return robot::approach_flanges(rig, best, cs.gripper, cs.plan); };
  // From rest: the pick's approach is the quicker of the two orders.
  double from_rest_s = 0;
  {
    sim::SimWorkcell cell(arm(), nut, world_from_nut, ws);
    robot::Rig rig = cell.rig(cell.as_built.as_calibration());
    const robot::Joints rest = rig.robot.state().joints;
    std::vector<double> order_s;
    for (const Pose& p : approaches(rig))
      order_s.push_back(rig.planner.plan(rest, p, robot::MotionKind::Joint, "approach").duration);
    robot::CycleLog log;
    const robot::PickResult r = robot::pick(rig, ranked, cs.gripper, cs.plan, cs.pick, log);
    ASSERT_TRUE(r.held) << r.reason;
    EXPECT_EQ(r.attempts[0].flipped, order_s[1] < order_s[0]) << order_s[0] << " s against " << order_s[1] << " s";
    from_rest_s = cell.robot.now();  // the arm's clock: motion, gripper and exposures
  }
  const std::vector<ViewCandidate> views = reachable_views(nut, world_from_nut);
  ASSERT_GE(views.size(), 6u);
  int orders_apart = 0;  // views after which the two orders' approaches differ by more than 0.3 s
  for (size_t k = 0; k < views.size(); k += views.size() / 6) {
    const ViewCandidate& v = views[k];
    sim::SimWorkcell cell(arm(), nut, world_from_nut, ws);
    robot::Rig rig = cell.rig(cell.as_built.as_calibration());
    const robot::Joints rest = rig.robot.state().joints;
    const double priced = robot::extra_views_motion_s(rig, rest, {v}, 20.0, {approaches(rig)});
    // Priced with a second grasp the re-plan might rank first: at most the slower onward move.
    if (planned.result.plan.grasps.size() > 1) {
      const std::vector<Pose> other = robot::approach_flanges(rig, planned.result.plan.grasps[1], cs.gripper, cs.plan);
      EXPECT_GE(robot::extra_views_motion_s(rig, rest, {v}, 20.0, {approaches(rig), other}), priced - 1e-9) << v.name;
    }
    robot::CycleLog flight;
    robot::Acquisition acq;
    acq.capture = planned.result.acquisition.capture;
    robot::take_extra_views(rig, {v}, 20.0, flight, acq);
    std::vector<double> order_s;
    for (const Pose& p : approaches(rig)) try {
        order_s.push_back(rig.planner.plan(rig.robot.state().joints, p, robot::MotionKind::Joint, "approach").duration);
      } catch (const robot::MotionError&) {
        order_s.push_back(1e9);
      }
    orders_apart += std::abs(order_s[0] - order_s[1]) > 0.3 && std::min(order_s[0], order_s[1]) < 1e9;
    robot::CycleLog log;
    const robot::PickResult r = robot::pick(rig, ranked, cs.gripper, cs.plan, cs.pick, log, rest);
    ASSERT_TRUE(r.held) << v.name << ": " << r.reason;
    ASSERT_EQ(r.attempts.size(), 1u) << v.name;
    const double added = cell.robot.now() - from_rest_s;
    EXPECT_NEAR(added, priced, 0.02) << v.name << ": the orders' approaches " << order_s[0] << " and " << order_s[1]
                                     << " s";
  }
  EXPECT_GE(orders_apart, 1) << "no view leaves the orders' approaches apart: the case this test is for is gone";
}

// The jaws close, force-limited, toward well under the plan: a model 2 mm too wide (or narrow) still
// closes on the part and reads as held, where closing only 2 mm under the plan read as empty.
TEST(Cycle, AModelTwoMillimetresOffStillReadsAsHeld) {
  static const CycleRun planned = run_on(sim::make_hex_nut(), sim::PoseKind::Flat, 1);
  ASSERT_FALSE(planned.result.plan.grasps.empty());
  for (double error : {2.0, 2.5, -2.0}) {
    // Off from the nut's true 30 mm across the flats.
    // The plan within 2 mm of the flats: 31.6 mm, with the cycle's masks grown by 2 px for an arm's
    // errors that this perfectly calibrated run does not have (at a real arm's errors, 30.0).
    Grasp off = planned.result.plan.grasps.front();
    EXPECT_NEAR(off.width, 30.0, 2.0);
    off.width = 30.0 + error;
    const PickOnTheNut p = pick_on_the_flat_nut({off});
    ASSERT_EQ(p.result.attempts.size(), 1u);
    EXPECT_TRUE(p.result.held) << "width error " << error << ": " << p.result.attempts[0].outcome;
    // The jaws stop on the flats: the planned closing axis tilts 1.4 degrees from the horizontal,
    // so the pads, seated over 15 mm of the flats' height, stop 15 tan(1.4) = 0.37 mm wide of them
    // (over the upper 8 mm only, with the tip on the closing line, 0.2 mm).
    EXPECT_NEAR(p.result.attempts[0].measured_width, 30.0, 0.5);
    EXPECT_TRUE(p.truth_holds);
  }
}

// Misregistered views carve the model narrower than the part, never wider: a stop up to the
// allowance wider than planned still reads as held, while a stop as far the other way (the jaws on
// something narrower than the planned surfaces), or wider than the allowance, backs off.
TEST(Cycle, AStopWiderThanPlannedIsAllowedMoreThanANarrowerOne) {
  static const CycleRun planned = run_on(sim::make_hex_nut(), sim::PoseKind::Flat, 1);
  ASSERT_FALSE(planned.result.plan.grasps.empty());
  const robot::CycleSettings cs;
  const double wider = cs.pick.width_tolerance_mm + cs.pick.wider_allowance_mm;
  // The planned width against the nut's true 30 mm across the flats: the stop is 30 mm each time.
  struct Case {
    double planned;
    bool held;
  };
  for (const Case c : {Case{30.0 - (wider - 0.5), true}, Case{30.0 - 4.0, true}, Case{30.0 + 4.0, false},
                       Case{30.0 - (wider + 1.5), false}}) {
    Grasp off = planned.result.plan.grasps.front();
    off.width = c.planned;
    off.inward_excess[0] = off.inward_excess[1] = 0;  // the stated error alone (the next test adds the hull's)
    const PickOnTheNut p = pick_on_the_flat_nut({off});
    const robot::PickResult& r = p.result;
    ASSERT_EQ(r.attempts.size(), 1u);
    EXPECT_NEAR(r.attempts[0].measured_width, 30.0, 0.5) << "planned " << c.planned;  // as above
    EXPECT_EQ(r.held, c.held) << "planned " << c.planned << ": " << r.attempts[0].outcome;
    if (c.held) EXPECT_TRUE(p.truth_holds) << "planned " << c.planned;
    else EXPECT_NE(r.attempts[0].outcome.find("not the planned surfaces"), std::string::npos) << r.attempts[0].outcome;
  }
}

// A visual hull is wider than the part where no view sees a face edge-on: the planner states that
// inward excess under each pad, and the pick accepts a stop that much narrower, and no more.
TEST(Cycle, TheHullsStatedInwardExcessWidensTheNarrowSideOfThePicksInterval) {
  static const CycleRun planned = run_on(sim::make_hex_nut(), sim::PoseKind::Flat, 1);
  ASSERT_FALSE(planned.result.plan.grasps.empty());
  const robot::CycleSettings cs;
  // Planned 35 mm on the nut's 30 mm: outside the stated error of 3 mm alone.
  struct Case {
    double excess0, excess1;
    bool held;
  };
  for (const Case c : {Case{0, 0, false}, Case{0.5, 0.5, false}, Case{2.0, 1.5, true}, Case{3.0, 3.0, true}}) {
    Grasp off = planned.result.plan.grasps.front();
    off.width = 35.0;
    off.inward_excess[0] = c.excess0;
    off.inward_excess[1] = c.excess1;
    const robot::WidthInterval accepted = robot::pick_width_interval(off, cs.pick);
    EXPECT_DOUBLE_EQ(accepted.low, 35.0 - cs.pick.width_tolerance_mm - c.excess0 - c.excess1);
    EXPECT_DOUBLE_EQ(accepted.high, 35.0 + cs.pick.width_tolerance_mm + cs.pick.wider_allowance_mm);
    const PickOnTheNut p = pick_on_the_flat_nut({off});
    const robot::PickResult& r = p.result;
    ASSERT_EQ(r.attempts.size(), 1u);
    EXPECT_EQ(r.held, c.held) << "excess " << c.excess0 << " + " << c.excess1 << ": " << r.attempts[0].outcome;
    EXPECT_DOUBLE_EQ(r.attempts[0].width_low, accepted.low);
    EXPECT_DOUBLE_EQ(r.attempts[0].width_high, accepted.high);
    if (!c.held) EXPECT_NE(r.attempts[0].outcome.find("not the planned surfaces"), std::string::npos);
  }
  // The planner states it: each pad's excess is at most 0.06 of its patch's extent (the hull's
  // lean between views 22.5 degrees apart, engine/observe/inward_excess.hpp; the nut's faces are
  // under 20 mm each way), and the nut's side faces, which the laser sees only in part, have some.
  double most = 0;
  for (const Grasp& g : planned.result.plan.grasps)
    for (double e : g.inward_excess) {
      EXPECT_GE(e, 0.0);
      EXPECT_LE(e, 0.06 * 20.0);
      most = std::max(most, e);
    }
  EXPECT_GT(most, 0.0);
}

// The flat nut on the arm's workcell, calibrated as built, ready to acquire with the arm's plan.
struct NutOnTheArm {
  sim::WorkcellSettings ws;
  const TriangleMesh nut = sim::make_hex_nut();
  sim::SimWorkcell cell{arm(), nut, sim::object_pose(nut, sim::PoseKind::Flat, 1), ws};
  robot::Rig rig = cell.rig(cell.as_built.as_calibration());
  robot::CycleLog log;
  robot::Acquisition acq;
  robot::AcquireSettings s{robot::arm_acquisition_plan()};
};

TEST(Cycle, AnUnreachableWaypointStopsTheRunBeforeAnyMotion) {
  NutOnTheArm w;
  auto& [ws, nut, cell, rig, log, acq, s] = w;
  s.plan.overview_height = 1500;  // beyond the arm's reach at every roll
  try {
    robot::acquire(rig, s, log, acq);
    FAIL() << "the overview is out of reach";
  } catch (const robot::MotionError& e) {
    EXPECT_EQ(e.command(), "overview");
  }
  EXPECT_EQ(cell.robot.moves(), 0);
  EXPECT_EQ(cell.robot.motion_seconds(), 0.0);
  // A gripper command outside its range is refused by name too.
  try {
    cell.robot.close_gripper(75.0);
    FAIL();
  } catch (const robot::MotionError& e) {
    EXPECT_NE(e.command().find("GRIP"), std::string::npos);
  }
}

// acquire.hpp promises that an unreachable laser sweep stops the cycle before the views move.
TEST(Cycle, AnUnreachableLaserSweepStopsTheRunBeforeTheViews) {
  NutOnTheArm w;
  auto& [ws, nut, cell, rig, log, acq, s] = w;
  s.plan.scan_height = 1500;  // the sweep is beyond reach; the overview and the views are not
  try {
    robot::acquire(rig, s, log, acq);
    FAIL() << "the laser sweep is out of reach";
  } catch (const robot::MotionError& e) {
    EXPECT_NE(e.command().find("laser sweep"), std::string::npos) << e.what();
  }
  EXPECT_EQ(cell.robot.moves(), 1) << "only the overview may have moved";
  EXPECT_TRUE(acq.capture.views.empty());
}

}  // namespace
}  // namespace beamgrasp

namespace beamgrasp {

// A stage's time is reported once, also when an error leaves the stage early; a dropped stage
// (a calibration that is refused) is not reported.
TEST(StageTimer, ReportsAStageOnceAlsoWhenAnErrorLeavesItAndNotWhenDropped) {
  robot::CycleLog log;
  try {
    robot::StageTimer stage(log, "views");
    std::this_thread::sleep_for(std::chrono::milliseconds(3));  // the stage's time must be the time it took
    throw std::runtime_error("motion refused");
  } catch (const std::runtime_error&) {
  }
  ASSERT_EQ(log.stages.size(), 1u);
  EXPECT_EQ(log.stages[0].name, "views");
  EXPECT_GE(log.stages[0].wall_ms, 2.5);  // recorded on the way out by the exception, not left at 0
  {
    robot::StageTimer stage(log, "model");
    stage.done();
    stage.done();
  }
  EXPECT_EQ(log.stages.size(), 2u);
  {
    robot::StageTimer stage(log, "calibrate");
    stage.drop();
  }
  EXPECT_EQ(log.stages.size(), 2u);
}

}  // namespace beamgrasp
