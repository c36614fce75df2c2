// Checked access to JSON fields: every failure names the key path (e.g. views[3].camera_from_world).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/pose.hpp"

namespace beamgrasp::io {

using nlohmann::json;

const json& require(const json& obj, const std::string& key, const std::string& path);
std::vector<double> numbers(const json& value, const std::string& path, size_t expected_length);
double number(const json& value, const std::string& path);
int integer(const json& value, const std::string& path);
std::string text(const json& value, const std::string& path);
// A rigid 4x4 pose of 16 row-major numbers.
Pose rigid_pose(const json& value, const std::string& path);

json pose_json(const Pose& p);
template <class V>
json vector_json(const V& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Reads and parses a JSON file; throws InputError naming the file ("cannot open" + what_if_missing,
// or "not valid JSON").
json read_json_file(const std::string& file, const std::string& what_if_missing);

// Writes text to `file` through a temporary name in the same folder, then renames it.
void write_text_atomically(const std::string& file, const std::string& text);

}  // namespace beamgrasp::io
