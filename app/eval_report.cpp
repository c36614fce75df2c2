#include "app/eval_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <tuple>

namespace beamgrasp::app {

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  const double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::string level_name(double l) { return fmt("%g", l); }

}  // namespace

nlohmann::json EvalRecord::to_json() const {
  nlohmann::json j;
  j["object"] = object;
  j["pose"] = pose;
  j["seed"] = seed;
  j["error_level"] = level;
  j["success"] = success;
  j["failure_stage"] = failure_stage;
  j["failure_reason"] = failure_reason;
  j["model"] = nlohmann::json::object();
  if (iou >= 0) j["model"] = {{"iou", iou}, {"top_rms_mm", top_rms_mm}, {"missed_fraction", missed_fraction}};
  if (registered >= 0)
    j["registration"] = {{"accepted", registered == 1},
                         {"incoherence_px", {{"before", incoherence_before_px}, {"after", incoherence_after_px}}}};
  j["planned_width_mm"] = planned_width;
  j["true_width_mm"] = true_width;
  if (gravity_lever_mm >= 0) j["gravity_lever_mm"] = gravity_lever_mm;
  if (width_in_interval >= 0) {
    j["accepted_width_mm"] = {width_low, width_high};
    j["closed_true_width_mm"] = closed_true_width;
    j["width_in_interval"] = width_in_interval == 1;
    j["lowest_finger_mm"] = lowest_finger_mm;
    j["fingers_clear_of_table"] = lowest_finger_mm >= 0;
  }
  j["stated_width_error_mm"] = width_error_mm;
  j["wider_allowance_mm"] = wider_allowance_mm;
  j["attempts"] = attempts;
  if (pad_laser_min >= 0) j["pad_laser_share_min"] = pad_laser_min;
  if (faces >= 0)
    j["faces"] = {{"restable_seen", faces}, {"covered_by_one_patch", faces_covered},
                  {"lowest_coverage", lowest_face_coverage < 0 ? nlohmann::json() : nlohmann::json(lowest_face_coverage)}};
  j["truth"] = {{"pad_rays", truth_geometric < 0 ? nlohmann::json() : nlohmann::json(truth_geometric == 1)},
                {"physics", truth_physics < 0 ? nlohmann::json() : nlohmann::json(truth_physics == 1)}};
  j["cycle_s"] = motion_s;
  j["host_ms"] = host_ms;
  j["stage_host_ms"] = stage_ms;
  j["stage_robot_s"] = stage_robot_s;
  if (extra_views >= 0) j["extra_views"] = {{"taken", extra_views}, {"priced_s", extra_priced_s}};
  return j;
}

std::pair<double, double> wilson_interval(int k, int n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double p = double(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double overall_success(const std::vector<EvalRecord>& records) {
  if (records.empty()) return 0;
  return double(std::count_if(records.begin(), records.end(), [](const EvalRecord& r) { return r.success; })) /
         double(records.size());
}

namespace {

std::string rate_cells(int k, int n) {
  const auto [lo, hi] = wilson_interval(k, n);
  return std::to_string(k) + "/" + std::to_string(n) + " | " + fmt("%.1f%%", 100.0 * k / std::max(1, n)) + " | " +
         fmt("%.1f", 100 * lo) + "-" + fmt("%.1f%%", 100 * hi);
}

// Success by object, pose and level (in the grid's order of first appearance), then by level.
void success_tables(std::ostringstream& md, const std::vector<EvalRecord>& records) {
  struct Key {
    std::string object, pose;
    double level;
    bool operator<(const Key& o) const { return std::tie(object, pose, level) < std::tie(o.object, o.pose, o.level); }
  };
  std::vector<Key> order;
  std::map<Key, std::pair<int, int>> cells;
  std::map<double, std::pair<int, int>> by_level;
  for (const auto& r : records) {
    const Key k{r.object, r.pose, r.level};
    if (!cells.count(k)) order.push_back(k);
    auto& c = cells[k];
    c.first += r.success;
    ++c.second;
    by_level[r.level].first += r.success;
    ++by_level[r.level].second;
  }
  md << "## Success by object, pose and error level\n\n| object | pose | level | held | rate | Wilson 95% |\n"
        "|---|---|---|---|---|---|\n";
  for (const Key& k : order)
    md << "| " << k.object << " | " << k.pose << " | " << level_name(k.level) << " | "
       << rate_cells(cells[k].first, cells[k].second) << " |\n";
  md << "\n## All objects and poses, by error level\n\n| level | held | rate | Wilson 95% |\n|---|---|---|---|\n";
  for (const auto& [l, c] : by_level) md << "| " << level_name(l) << " | " << rate_cells(c.first, c.second) << " |\n";
  const int total_ok = int(std::count_if(records.begin(), records.end(), [](const EvalRecord& r) { return r.success; }));
  md << "| all | " << rate_cells(total_ok, int(records.size())) << " |\n";
}

// Failures by stage and reason, most frequent first.
void failure_table(std::ostringstream& md, const std::vector<EvalRecord>& records) {
  std::map<std::pair<std::string, std::string>, int> fails;
  for (const auto& r : records)
    if (!r.success) ++fails[{r.failure_stage, r.failure_reason.substr(0, 160)}];
  md << "\n## Failures by stage and reason\n\n";
  if (fails.empty()) {
    md << "None.\n";
    return;
  }
  md << "| stage | reason | runs |\n|---|---|---|\n";
  std::vector<std::pair<int, std::pair<std::string, std::string>>> sorted;
  for (const auto& [k, n] : fails) sorted.push_back({-n, k});
  std::sort(sorted.begin(), sorted.end());
  for (const auto& [n, k] : sorted) {
    std::string reason = k.second;
    std::replace(reason.begin(), reason.end(), '|', '/');
    md << "| " << k.first << " | " << reason << " | " << -n << " |\n";
  }
}

// The arm's cycle time, the host's per run, and each stage's host time.
void time_table(std::ostringstream& md, const std::vector<EvalRecord>& records) {
  std::vector<double> cycle, host;
  std::map<std::string, std::vector<double>> stages;
  std::vector<std::string> stage_order;
  for (const auto& r : records) {
    if (r.motion_s > 0) cycle.push_back(r.motion_s);
    host.push_back(r.host_ms);
    for (const auto& [name, ms] : r.stage_ms) {
      if (!stages.count(name)) stage_order.push_back(name);
      stages[name].push_back(ms);
    }
  }
  md << "\n## Times\n\nRobot cycle time (simulated motion, gripper and exposures): median "
     << fmt("%.1f s", quantile(cycle, 0.5)) << ", p95 " << fmt("%.1f s", quantile(cycle, 0.95))
     << ". Host time per run (rendering the simulated camera included): median " << fmt("%.0f ms", quantile(host, 0.5))
     << ", p95 " << fmt("%.0f ms", quantile(host, 0.95)) << ".\n\n| stage | host median | host p95 |\n|---|---|---|\n";
  for (const auto& name : stage_order)
    md << "| " << name << " | " << fmt("%.1f ms", quantile(stages[name], 0.5)) << " | "
       << fmt("%.1f ms", quantile(stages[name], 0.95)) << " |\n";
}

// The model's accuracy, the planned width against the true one, the faces and the pads' evidence.
void model_paragraphs(std::ostringstream& md, const std::vector<EvalRecord>& records) {
  std::vector<double> iou, width_err;
  int under = 0;  // planned narrower than the part by more than the stated error
  int faces = 0, faces_covered = 0, with_pads = 0, pads_observed = 0;
  std::vector<double> lowest_face, pad_laser, interval_span;
  int closed = 0, inside = 0, into_table = 0;
  for (const auto& r : records) {
    if (r.width_in_interval >= 0) {
      ++closed;
      inside += r.width_in_interval;
      into_table += r.lowest_finger_mm < 0;
      interval_span.push_back(r.width_high - r.width_low);
    }
    if (r.iou >= 0) iou.push_back(r.iou);
    if (r.pad_laser_min >= 0) {
      ++with_pads;
      pads_observed += r.pad_laser_min >= 0.5;
      pad_laser.push_back(r.pad_laser_min);
    }
    if (r.faces > 0) {
      faces += r.faces;
      faces_covered += r.faces_covered;
      lowest_face.push_back(r.lowest_face_coverage);
    }
    if (r.success && r.true_width > 0) {
      width_err.push_back(r.planned_width - r.true_width);
      under += r.planned_width < r.true_width - r.width_error_mm;
    }
  }
  md << "\nModel IoU at the beam size: median " << fmt("%.3f", quantile(iou, 0.5)) << ", p5 " << fmt("%.3f", quantile(iou, 0.05))
     << ". Planned minus true width of the grasps held: median " << fmt("%+.2f mm", quantile(width_err, 0.5)) << ", p5 "
     << fmt("%+.2f", quantile(width_err, 0.05)) << ", p95 " << fmt("%+.2f mm", quantile(width_err, 0.95))
     << "; narrower than the part by more than the model's stated error (the pick's tolerance, "
     << fmt("%.1f mm", records.empty() ? 3.0 : records.front().width_error_mm) << ", with "
     << fmt("%.1f mm", records.empty() ? 4.5 : records.front().wider_allowance_mm)
     << " more allowed on that side, where misregistration puts it): " << under << " of " << width_err.size() << ".\n";
  md << "\nThe width interval (the jaw stops the pick accepts: the model's stated error, the hull's inward excess "
        "under each pad, and the wide side's allowance) held the part's true width along the closing line in "
     << inside << " of " << closed << " runs whose jaws closed (" << fmt("%.1f%%", closed ? 100.0 * inside / closed : 0.0)
     << "); its span: median " << fmt("%.1f mm", quantile(interval_span, 0.5)) << ", p95 "
     << fmt("%.1f mm", quantile(interval_span, 0.95)) << ". Fingers below the table when the jaws closed: " << into_table
     << " of " << closed << ".\n";
  md << "\nPatches follow faces: of the true faces a 20 mm pad can rest on that a view saw, " << faces_covered
     << " of " << faces << " (" << fmt("%.1f%%", faces ? 100.0 * faces_covered / faces : 0.0)
     << ") are covered for at least 80% of their seen area by one patch; the lowest face per run: median "
     << fmt("%.2f", quantile(lowest_face, 0.5)) << ", p5 " << fmt("%.2f", quantile(lowest_face, 0.05)) << ".\n";
  md << "\nPads on observed surface: in " << pads_observed << " of " << with_pads
     << " runs with a grasp both pads rest at least 50% on laser-observed surface; the smaller pad's laser share: "
        "median "
     << fmt("%.2f", quantile(pad_laser, 0.5)) << ", p5 " << fmt("%.2f", quantile(pad_laser, 0.05)) << ".\n";
}

}  // namespace

std::string summary_markdown(const std::vector<EvalRecord>& records, const std::string& command) {
  std::ostringstream md;
  md << "# beamgrasp eval\n\n`" << command << "`\n\n";
  success_tables(md, records);
  failure_table(md, records);
  time_table(md, records);
  model_paragraphs(md, records);
  return md.str();
}

}  // namespace beamgrasp::app
