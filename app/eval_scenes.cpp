#include "app/eval_scenes.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>

#include "app/eval_report.hpp"

namespace beamgrasp::app {

using nlohmann::json;

std::vector<SceneGridRun> scene_grid(const std::vector<std::string>& pool, const std::vector<int>& sizes,
                                     const std::vector<unsigned>& seeds, const std::vector<double>& levels) {
  std::vector<SceneGridRun> grid;
  for (int size : sizes)
    for (double level : levels)
      for (unsigned seed : seeds) {
        SceneGridRun g{size, seed, level, {}};
        std::mt19937 rng(seed * 2654435761u + unsigned(size) * 40503u);
        std::vector<std::string> bag;
        while (int(g.objects.size()) < size) {
          if (bag.empty()) {
            bag = pool;
            std::shuffle(bag.begin(), bag.end(), rng);
          }
          g.objects.push_back(bag.back());
          bag.pop_back();
        }
        grid.push_back(std::move(g));
      }
  return grid;
}

namespace {

// What names a scene in its line: the size, the seed, the level and the objects drawn.
json scene_line(const SceneGridRun& g) {
  return {{"scene_size", g.size}, {"seed", g.seed}, {"level", g.level}, {"objects", g.objects}};
}

}  // namespace

json scene_record(const SceneGridRun& g, const sim::SceneRunOutcome& o) {
  json j = scene_line(g);
  int touching = 0;  // pairs of the layout whose footprints touch
  for (size_t a = 0; a < o.layout.size(); ++a)
    for (size_t b = a + 1; b < o.layout.size(); ++b) touching += sim::footprint_gap(o.layout[a], o.layout[b]) < 1.0;
  j["touching_pairs"] = touching;
  j["cleared"] = o.cleared;
  j["picked"] = o.picked;
  j["attempts"] = o.attempts.size();
  j["knocked_off"] = o.knocked_off.size();
  j["reason"] = o.reason;
  if (!o.error.empty()) j["error"] = o.error;
  j["host_ms"] = o.host_ms;
  j["motion_s"] = o.motion_s;
  double model_ms = 0, model_wall_ms = 0, plan_ms = 0;
  j["per_attempt"] = json::array();
  for (const sim::SceneAttemptRecord& r : o.attempts) {
    int confirmed = 0, phantoms = 0, split = 0;
    for (const SceneObject& so : r.cycle.scene.objects) {
      confirmed += so.status == ObjectStatus::Confirmed;
      phantoms += so.status == ObjectStatus::Phantom;
      split += so.split_from_neighbour;
    }
    j["per_attempt"].push_back({{"verdict", r.verdict},
                                {"held", r.held},
                                {"object", r.true_object >= 0 ? json(g.objects[size_t(r.true_object)]) : json(nullptr)},
                                {"modelled", r.cycle.scene.objects.size()},
                                {"confirmed", confirmed},
                                {"phantoms", phantoms},
                                {"split", split},
                                {"ambiguous_before_aim", r.cycle.ambiguous_before_aim},
                                {"aimed_sweeps", r.cycle.aimed_sweeps.size()},
                                {"model_wall_ms", r.model_wall_ms},
                                {"plan_ms", r.plan_ms},
                                {"on_table", r.on_table.size()},
                                {"knocked_off", r.knocked_off.size()},
                                {"reason", r.reason}});
    model_ms += r.model_ms;
    model_wall_ms += r.model_wall_ms;
    plan_ms += r.plan_ms;
  }
  j["model_ms"] = model_ms;  // the model stages of every attempt
  // Wall time of every attempt's modelling and planning (the aimed sweeps' second rounds
  // included): the scene's host cost, to set against a single object's model and plan stages.
  j["model_wall_ms"] = model_wall_ms;
  j["plan_ms"] = plan_ms;
  return j;
}

json unlaid_scene_record(const SceneGridRun& g, const std::string& why) {
  json j = scene_line(g);
  j["laid_out"] = false;
  j["cleared"] = false;
  j["picked"] = 0;
  j["attempts"] = 0;
  j["knocked_off"] = 0;
  j["reason"] = "not laid out: " + why;
  j["per_attempt"] = json::array();
  return j;
}

std::string scene_summary_markdown(const std::vector<json>& records, const std::string& command) {
  struct Tally {
    int scenes = 0, cleared = 0, attempts = 0, tried = 0, held = 0, knocked = 0, touching = 0, touching_cleared = 0;
    double host_ms = 0;
    int objects = 0;
  };
  std::map<int, Tally> by;
  std::vector<const json*> unlaid;
  for (const json& r : records) {
    if (!r.value("laid_out", true)) {
      unlaid.push_back(&r);
      continue;
    }
    Tally& t = by[r["scene_size"].get<int>()];
    ++t.scenes;
    t.cleared += r["cleared"].get<bool>();
    if (r.value("touching_pairs", 0) > 0) {
      ++t.touching;
      t.touching_cleared += r["cleared"].get<bool>();
    }
    t.objects += r["scene_size"].get<int>();
    t.host_ms += r["host_ms"].get<double>();
    for (const json& a : r["per_attempt"]) {
      ++t.attempts;
      const std::string v = a["verdict"];
      if (v == "held" || v == "dropped" || v == "missed") ++t.tried;
      t.held += a["held"].get<bool>();
      t.knocked += a["knocked_off"].get<int>();
    }
  }
  std::ostringstream md;
  md << "# Clearing the table\n\n`" << command << "`\n\n"
     << "| objects | scenes | cleared | Wilson 95% | picks held / tried | Wilson 95% | knocked off / attempt | "
        "scenes with two touching: cleared | host s / object |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  char b[400];
  for (const auto& [size, t] : by) {
    const auto [cl, ch] = wilson_interval(t.cleared, t.scenes);
    const auto [pl, ph] = wilson_interval(t.held, t.tried);
    std::snprintf(b, sizeof b,
                  "| %d | %d | %d (%.1f%%) | %.1f-%.1f%% | %d / %d (%.1f%%) | %.1f-%.1f%% | %d / %d | %d of %d | %.1f |\n",
                  size, t.scenes, t.cleared, 100.0 * t.cleared / std::max(1, t.scenes), 100 * cl, 100 * ch, t.held,
                  t.tried, 100.0 * t.held / std::max(1, t.tried), 100 * pl, 100 * ph, t.knocked, t.attempts,
                  t.touching_cleared, t.touching, t.host_ms / 1000.0 / std::max(1, t.objects));
    md << b;
  }
  md << "\n## Scenes not cleared\n\n";
  int shown = 0;
  for (const json& r : records) {
    if (r["cleared"].get<bool>() || !r.value("laid_out", true)) continue;
    std::string objs;
    for (const auto& o : r["objects"]) {
      if (!objs.empty()) objs += ',';
      objs += o.get<std::string>();
    }
    std::snprintf(b, sizeof b, "- %s, seed %u, level %g: ", objs.c_str(), r["seed"].get<unsigned>(), r["level"].get<double>());
    md << b << r["reason"].get<std::string>();
    for (const json& a : r["per_attempt"])
      if (!a["held"].get<bool>()) md << "; " << a["verdict"].get<std::string>() << ": " << a["reason"].get<std::string>().substr(0, 200);
    md << "\n";
    ++shown;
  }
  if (shown == 0) md << "None.\n";
  if (!unlaid.empty()) {
    md << "\n## Scenes not laid out (not counted above)\n\n";
    for (const json* r : unlaid) {
      std::string objs;
      for (const auto& o : (*r)["objects"]) objs += (objs.empty() ? "" : ",") + o.get<std::string>();
      std::snprintf(b, sizeof b, "- %s, seed %u: ", objs.c_str(), (*r)["seed"].get<unsigned>());
      md << b << (*r)["reason"].get<std::string>() << "\n";
    }
  }
  return md.str();
}

}  // namespace beamgrasp::app
