// run.json (io/run_report.hpp): the status wording a reader acts on, and the file as written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/run_report.hpp"

using namespace beamgrasp;

namespace {

io::RunReport held_report() {
  io::RunReport r;
  r.robot = "sim";
  r.object = "hexnut";
  r.pose = "flat";
  r.seed = 3;
  r.stages = {{"overview", 12.5, 1.0}, {"model", 20.0, 0.0}};
  r.pick.held = true;
  r.pick.rank = 0;
  r.pick.attempts = {{0, false, "held", 30.1, 30.0}};
  return r;
}

}  // namespace

TEST(RunReport, StatusSaysHeldStoppedOrThatTheStopWasNotConfirmed) {
  io::RunReport r = held_report();
  EXPECT_EQ(io::run_status(r), "held");
  r.pick.held = false;
  EXPECT_EQ(io::run_status(r), "not held");
  r.error = "motion refused: approach";
  r.stop_confirmed = true;
  EXPECT_EQ(io::run_status(r), "stopped");
  EXPECT_EQ(io::run_report_json(r)["stop"], "confirmed");
  r.stop_confirmed = false;
  EXPECT_EQ(io::run_status(r), "stop not confirmed");
  EXPECT_EQ(io::run_report_json(r)["stop"], "NOT confirmed: power the arm down");
}

TEST(RunReport, TheFileHoldsStagesTruthAndModelAndReplacesBadBytes) {
  io::RunReport r = held_report();
  r.pick.truth_pad_rays = true;
  r.pick.truth_physics = false;
  r.pick.physics_detail = "slipped";
  r.model = io::RunReport::Model{1200, 0.81, 0.05, 0.3};
  r.events = {"controller said \xff\xfe"};  // not UTF-8
  const auto file = std::filesystem::temp_directory_path() / "beamgrasp-run-report-test.json";
  io::write_run_report(file, r);
  std::ifstream in(file);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "run/1");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_DOUBLE_EQ(j["wall_ms"].get<double>(), 32.5);
  EXPECT_EQ(j["stages"].size(), 2u);
  EXPECT_EQ(j["pick"]["held_on_truth"], false);  // the physics, where it ran, is the judge
  EXPECT_EQ(j["pick"]["truth"]["pad_rays"], true);
  EXPECT_EQ(j["model"]["triangles"], 1200);
  EXPECT_FALSE(j.contains("error"));
  EXPECT_FALSE(j.contains("failure"));
  std::filesystem::remove(file);
}
