#include "io/json_fields.hpp"

#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "base/error.hpp"
#include "engine/core/printable_text.hpp"
#include "io/input_file.hpp"
#include "io/limits.hpp"
#include "io/output_folder.hpp"

namespace beamgrasp::io {

const json& require(const json& obj, const std::string& key, const std::string& path) {
  if (!obj.is_object()) throw InputError(path, "expected an object");
  auto it = obj.find(key);
  const std::string where = path.empty() ? key : path + "." + key;
  if (it == obj.end()) throw InputError(where, "missing required key");
  return *it;
}

double number(const json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "expected a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw InputError(path, "non-finite number");
  return x;
}

int integer(const json& value, const std::string& path) {
  if (!value.is_number_integer()) throw InputError(path, "expected an integer");
  // An unsigned 2^40 would wrap to 0 through get<int>(): range-check in the widest type first.
  if (value.is_number_unsigned() ? value.get<std::uint64_t>() > std::uint64_t(INT_MAX)
                                 : (value.get<std::int64_t>() > INT_MAX || value.get<std::int64_t>() < INT_MIN))
    throw InputError(path, "integer " + value.dump() + " is out of range");
  return value.get<int>();
}

std::string text(const json& value, const std::string& path) {
  if (!value.is_string()) throw InputError(path, "expected a string");
  return value.get<std::string>();
}

std::vector<double> numbers(const json& value, const std::string& path, size_t expected_length) {
  if (!value.is_array()) throw InputError(path, "expected an array of " + std::to_string(expected_length) + " numbers");
  if (value.size() != expected_length)
    throw InputError(path, "expected " + std::to_string(expected_length) + " numbers, got " +
                               std::to_string(value.size()));
  std::vector<double> out;
  out.reserve(expected_length);
  for (size_t i = 0; i < value.size(); ++i) {
    // nlohmann parses NaN/Infinity as null (not JSON): both count as non-finite.
    if (value[i].is_null()) throw InputError(path + "[" + std::to_string(i) + "]", "non-finite number");
    out.push_back(number(value[i], path + "[" + std::to_string(i) + "]"));
  }
  return out;
}

Pose rigid_pose(const json& value, const std::string& path) {
  const auto v = numbers(value, path, 16);
  Pose p;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) p(r, c) = v[4 * r + c];
  if (!is_rigid(p))
    throw InputError(path, "pose is not rigid (rotation must be orthonormal within 1e-6 with "
                           "determinant +1, last row 0 0 0 1)");
  if (const double far = p.topRightCorner<3, 1>().cwiseAbs().maxCoeff(); far > limits::kMaxCoordinateMm)
    throw InputError(path, "translation of " + number_text(far) + " mm from the origin, over the limit of " +
                               number_text(limits::kMaxCoordinateMm) + " mm");
  return p;
}

json pose_json(const Pose& p) {
  json a = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(p(r, c));
  return a;
}

json read_json_file(const std::string& file, const std::string& what_if_missing) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec) && !what_if_missing.empty())
    throw InputError(file, "cannot open " + what_if_missing + ": file does not exist");
  const std::string bytes = read_regular_file(file, "JSON file", limits::kMaxJsonFileBytes);
  try {
    return json::parse(bytes);
  } catch (const json::exception& e) {
    // The parser quotes the token it stopped at, which may be megabytes of the input: capped here.
    throw InputError(file, "not valid JSON: " + printable(e.what(), 300));
  }
}

void write_text_atomically(const std::string& file, const std::string& body) { write_file_atomically(file, body); }

}  // namespace beamgrasp::io
