// grasp.json exactly as shared/spec/grasp-format.md says, and the gripper file.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/grasp/grasp.hpp"
#include "engine/observe/surface_evidence.hpp"

namespace beamgrasp::io {

struct GraspFileInputs {
  const PlanResult* plan = nullptr;
  Gripper gripper;
  PlanSettings settings;
  std::optional<Pose> robot_from_world;
  std::map<std::string, double> timings_ms;  // silhouettes, carve, laser, combine, plan
  // Optional, one per plan->grasps entry: the evidence under each pad (engine/observe/surface_evidence.hpp),
  // written as each contact's "evidence".
  std::vector<std::array<EvidenceShares, 2>> contact_evidence;
  // With contact_evidence: how the views were taken, one clause for grasp.observation's why_not
  // (engine/observe/grasp_observation.hpp), e.g. "no extra views were taken (--views fixed)".
  std::string looked;
};

// Writes atomically. found is plan->grasps non-empty; the best grasp is `grasp`, all of them
// (best first) are under `ranked`, rejections by reason under `candidates`. With contact_evidence,
// grasp.observation says whether both pads rest on laser-observed surface, and if not why not.
void write_grasp_file(const std::filesystem::path& file, const GraspFileInputs& in);

// A gripper file: JSON with any of max_opening, jaw_width, jaw_length, finger_length,
// finger_thickness (mm); the rest keep their defaults. Throws InputError naming the file and key.
Gripper read_gripper(const std::filesystem::path& file);
// The same checks on a parsed document; `file` names it in every message.
Gripper gripper_from_json(const nlohmann::json& j, const std::filesystem::path& file);

}  // namespace beamgrasp::io
