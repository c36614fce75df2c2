// Whether the chosen grasp's pads rest on laser-observed surface, and why not
// (engine/observe/grasp_observation.hpp): the verdict's rules, and what grasp.json says on a bundled capture.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "engine/observe/grasp_observation.hpp"
#include "engine/model/model_pipeline.hpp"
#include "io/capture_io.hpp"
#include "io/grasp_io.hpp"

using namespace beamgrasp;

namespace {

EvidenceShares pad(double laser, double silhouette, double area = 100.0) {
  return EvidenceShares{laser, silhouette, 1.0 - laser - silhouette, area};
}

}  // namespace

TEST(GraspObservation, BothPadsObservedNeedNoReason) {
  const GraspObservation o = judge_grasp_observation({{pad(0.9, 0.1), pad(0.5, 0.5)}}, "looked");
  EXPECT_TRUE(o.pads_observed);
  EXPECT_EQ(o.first_observed_rank, 0);
  EXPECT_DOUBLE_EQ(o.smaller_laser_share, 0.5);
  EXPECT_TRUE(o.why_not.empty());
}

TEST(GraspObservation, SaysWhatThePadRestsOnAndWhichRankedGraspWasObserved) {
  const GraspObservation o =
      judge_grasp_observation({{pad(0.8, 0.2), pad(0.25, 0.5)}, {pad(0.1, 0.9), pad(0.9, 0.1)}, {pad(0.6, 0.4), pad(0.7, 0.3)}},
                              "no extra views were taken");
  EXPECT_FALSE(o.pads_observed);
  EXPECT_EQ(o.first_observed_rank, 2);
  EXPECT_DOUBLE_EQ(o.smaller_laser_share, 0.25);
  // Only the pad under the threshold is described, with its three shares.
  EXPECT_EQ(o.why_not.find("contact 0"), std::string::npos) << o.why_not;
  EXPECT_NE(o.why_not.find("contact 1 is 25% laser-observed (50% only bounded by silhouettes, 25% never tested)"),
            std::string::npos)
      << o.why_not;
  EXPECT_NE(o.why_not.find("ranked grasp 2 has both pads observed"), std::string::npos) << o.why_not;
  EXPECT_NE(o.why_not.find("no extra views were taken"), std::string::npos) << o.why_not;
}

TEST(GraspObservation, APadOverNoSurfaceIsNotObserved) {
  const GraspObservation o = judge_grasp_observation({{pad(1.0, 0.0), pad(0, 0, 0.0)}, {pad(0.2, 0.8), pad(0.2, 0.8)}}, "");
  EXPECT_FALSE(o.pads_observed);
  EXPECT_EQ(o.first_observed_rank, -1);
  EXPECT_NE(o.why_not.find("contact 1 has no model surface under its pad"), std::string::npos) << o.why_not;
  EXPECT_NE(o.why_not.find("none of the 2 ranked grasps"), std::string::npos) << o.why_not;
}

// The flat bracket's grasp closes on the plate's edges, which only silhouettes bound: grasp.json
// says so, pad by pad, with the shares its contacts carry.
TEST(GraspObservation, TheFlatBracketsGraspFileSaysWhyItsPadsAreNotObserved) {
  const std::filesystem::path dir = std::filesystem::path(BEAMGRASP_SOURCE_DIR) / "datasets" / "bracket-flat";
  const Capture capture = io::read_capture(dir);
  const ModelResult model = build_model(capture, {});
  const PlanResult plan = plan_grasp(model.mesh, Gripper{}, PlanSettings{});
  ASSERT_FALSE(plan.grasps.empty());
  EvidenceSettings es;
  es.beam_size = model.beams.beam_size;
  io::GraspFileInputs in;
  in.plan = &plan;
  in.contact_evidence =
      grasp_evidence(plan.surface, surface_evidence(plan.surface, capture, model.silhouettes, model.laser, es),
                     plan.grasps, in.gripper);
  in.looked = "the test's views";
  const std::filesystem::path out = std::filesystem::path(testing::TempDir()) / "observation_grasp.json";
  io::write_grasp_file(out, in);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out));
  const nlohmann::json& o = j.at("grasp").at("observation");
  const nlohmann::json& contacts = j.at("grasp").at("contacts");
  const double l0 = contacts[0].at("evidence").at("laser"), l1 = contacts[1].at("evidence").at("laser");
  std::printf("pads laser %.2f / %.2f: %s\n", l0, l1, o.value("why_not", "").c_str());
  EXPECT_DOUBLE_EQ(o.at("smaller_laser_share").get<double>(), std::min(l0, l1));
  EXPECT_EQ(o.at("pads_observed").get<bool>(), l0 >= 0.5 && l1 >= 0.5);
  ASSERT_FALSE(o.at("pads_observed").get<bool>()) << "the plate's edges are only bounded by silhouettes";
  const std::string why = o.at("why_not");
  EXPECT_NE(why.find("only bounded by silhouettes"), std::string::npos) << why;
  EXPECT_NE(why.find("the test's views"), std::string::npos) << why;
  for (int side = 0; side < 2; ++side)
    EXPECT_EQ(why.find("contact " + std::to_string(side)) != std::string::npos,
              contacts[size_t(side)].at("evidence").at("laser").get<double>() < 0.5)
        << why;
}
