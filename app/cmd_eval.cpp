// `beamgrasp eval`: the whole simulated cycle over a grid of objects x poses x seeds x error levels,
// on every core, with the success rate a user cares about and every failure's stage and reason.
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "app/commands.hpp"
#include "robot/sim/household_set.hpp"
#include "app/model_options.hpp"
#include "app/eval_report.hpp"
#include "app/eval_scenes.hpp"
#include "app/success_plot.hpp"
#include "base/error.hpp"
#include "eval/face_coverage.hpp"
#include "engine/pipeline/plan_capture.hpp"
#include "io/grasp_io.hpp"
#include "io/json_fields.hpp"
#include "io/output_folder.hpp"
#include "robot/rig_calibration.hpp"
#include "robot/cycle/calibrate_rig.hpp"
#include "robot/runs/sim_run.hpp"

namespace beamgrasp::app {

namespace fs = std::filesystem;

namespace {

struct EvalOptions {
  std::string objects = "hexnut,bracket", poses = "flat,tilted,random", seeds = "1-5", levels = "1";
  std::string out, calibration, calibrate = "once", gripper;
  int jobs = 0;
  ModelOptions model;
  ViewOptions views;
  bool no_physics = false;
  double min_success = -1;
  std::string scene_sizes;  // --scene-size: scenes of several objects instead of one
  int scenes = 0;           // --scenes K: seeds 1-K
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// "1-50", "3", "1,4,9-12". Each seed is a 32-bit unsigned number (a larger one is out of range,
// not taken modulo 2^32), and the list is counted before it is expanded: at most kMaxEvalSeeds.
constexpr unsigned long long kMaxEvalSeeds = 100'000;
constexpr unsigned long long kMaxEvalRuns = 100'000;  // objects x poses x levels x seeds

std::vector<unsigned> parse_seeds(const std::string& text) {
  const auto seed = [](const std::string& digits, const std::string& part) {
    if (digits.empty() || digits.size() > 12 || digits.find_first_not_of("0123456789") != std::string::npos)
      throw CLI::ValidationError("--seeds", "expected N, A-B or a comma list of them, got '" + part + "'");
    const unsigned long long v = std::stoull(digits);
    if (v > 0xffffffffull)
      throw CLI::ValidationError("--seeds", "seed " + digits + " is out of range (0 to 4294967295)");
    return v;
  };
  std::vector<std::pair<unsigned long long, unsigned long long>> ranges;
  unsigned long long count = 0;
  for (const std::string& part : split(text)) {
    const auto dash = part.find('-');
    const unsigned long long a = seed(part.substr(0, dash), part);
    const unsigned long long b = dash == std::string::npos ? a : seed(part.substr(dash + 1), part);
    if (b < a) throw CLI::ValidationError("--seeds", "range '" + part + "' ends before it starts");
    count += b - a + 1;
    if (count > kMaxEvalSeeds)
      throw InputError("--seeds", "over the limit of " + std::to_string(kMaxEvalSeeds) + " seeds");
    ranges.emplace_back(a, b);
  }
  if (ranges.empty()) throw CLI::ValidationError("--seeds", "no seed given");
  std::vector<unsigned> seeds;
  seeds.reserve(count);
  for (const auto& [a, b] : ranges)
    for (unsigned long long v = a; v <= b; ++v) seeds.push_back(unsigned(v));
  return seeds;
}

std::vector<double> parse_levels(const std::string& text) {
  std::vector<double> levels;
  for (const std::string& part : split(text)) {
    size_t used = 0;
    double v = -1;
    try {
      v = std::stod(part, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (used != part.size() || !(v >= 0 && v <= 10))
      throw CLI::ValidationError("--error-levels", "expected numbers from 0 to 10, got '" + part + "'");
    levels.push_back(v);
  }
  if (levels.empty()) throw CLI::ValidationError("--error-levels", "no level given");
  return levels;
}

// Names, "set" (the object set), "household" (the household set), or a folder (each PLY, STL or OBJ file in it, sorted).
std::vector<std::string> expand_objects(const std::string& text) {
  std::vector<std::string> out;
  for (const std::string& name : split(text)) {
    if (name == "set") {
      for (const auto& n : sim::object_set_names()) out.push_back(n);
    } else if (name == "household") {
      for (const auto& n : sim::household_set_names()) out.push_back(n);
    } else if (fs::is_directory(name)) {
      std::vector<std::string> files;
      for (const auto& e : fs::directory_iterator(name)) {
        std::string ext = e.path().extension().string();
        for (auto& c : ext) c = char(std::tolower(c));
        if (e.is_regular_file() && (ext == ".ply" || ext == ".stl" || ext == ".obj")) files.push_back(e.path().string());
      }
      if (files.empty()) throw InputError(name, "no mesh file (.ply, .stl, .obj) in this folder");
      std::sort(files.begin(), files.end());
      out.insert(out.end(), files.begin(), files.end());
    } else {
      out.push_back(name);
    }
  }
  if (out.empty()) throw CLI::ValidationError("--objects", "no object given");
  return out;
}

struct GridRun {
  std::string object, pose;
  unsigned seed;
  double level;
};

// How the run's patches follow the true object's faces (eval/face_coverage.hpp).
void record_face_coverage(const sim::SimRunOutcome& o, const TriangleMesh& object_mesh, EvalRecord& r) {
  const PlanResult& plan = o.result.plan;
  if (!o.result.model || plan.surface.triangles.empty()) return;
  const std::vector<FaceCoverage> faces = face_coverage(transformed(object_mesh, o.world_from_object), plan.surface,
                                                        plan.labels, view_centres(o.result.acquisition.capture));
  r.faces = int(faces.size());
  for (const FaceCoverage& f : faces) {
    r.faces_covered += f.covered >= 0.8;
    if (r.lowest_face_coverage < 0 || f.covered < r.lowest_face_coverage) r.lowest_face_coverage = f.covered;
  }
}

// The rank of the grasp the pick used: the one that held, else the best.
int rank_used(const sim::SimRunOutcome& o) { return o.result.pick.held && o.result.pick.rank >= 0 ? o.result.pick.rank : 0; }

// The laser share under the pads of the grasp the pick used.
void record_pad_evidence(const sim::SimRunOutcome& o, const Gripper& gripper, EvalRecord& r) {
  const PlanResult& plan = o.result.plan;
  if (!o.result.model || plan.grasps.empty()) return;
  const int rank = rank_used(o);
  const auto pads =
      pad_evidence(o.result.acquisition.capture, *o.result.model, plan, {o.result.grasp_at(rank)}, gripper).front();
  r.pad_laser_min = std::min(pads[0].laser, pads[1].laser);
}

EvalRecord record_of(const GridRun& g, const sim::SimRunOutcome& o, const robot::CycleLog& log, double beam_size) {
  EvalRecord r;
  r.object = g.object;
  r.pose = g.pose;
  r.seed = g.seed;
  r.level = g.level;
  r.success = o.success;
  r.failure_stage = robot::run_stage_name(o.failure_stage);
  r.failure_reason = o.failure_reason;
  if (o.accuracy) {
    r.iou = o.accuracy->iou;
    r.top_rms_mm = o.accuracy->top_rms;
    r.missed_fraction = o.accuracy->missed_fraction;
  }
  if (o.result.model && o.result.model->registration) {
    r.registered = o.result.model->registration->accepted ? 1 : 0;
    r.incoherence_before_px = o.result.model->registration->incoherence_before_px;
    r.incoherence_after_px = o.result.model->registration->incoherence_after_px;
  }
  r.planned_width = o.planned_width;
  if (!o.result.plan.grasps.empty()) r.gravity_lever_mm = o.result.grasp_at(rank_used(o)).gravity_lever_mm;
  r.true_width = o.true_width;
  if (o.width_check) {
    r.width_low = o.width_check->low;
    r.width_high = o.width_check->high;
    r.closed_true_width = o.width_check->true_width;
    r.width_in_interval = r.closed_true_width >= r.width_low && r.closed_true_width <= r.width_high;
    r.lowest_finger_mm = o.width_check->lowest_finger_mm;
  }
  r.width_error_mm = robot::pick_width_tolerance(robot::PickSettings{}, beam_size);
  r.wider_allowance_mm = robot::PickSettings{}.wider_allowance_mm;
  r.motion_s = o.motion_s;
  r.host_ms = o.host_ms;
  r.attempts = int(o.result.pick.attempts.size());
  if (o.truth_geometric) r.truth_geometric = *o.truth_geometric;
  if (o.truth_physics) r.truth_physics = *o.truth_physics;
  for (const auto& st : log.stages) {
    r.stage_ms[st.name] += st.wall_ms;
    r.stage_robot_s[st.name] += st.motion_s;
  }
  if (o.result.extra_views) {
    r.extra_views = int(o.result.extra_views->chosen.size());
    r.extra_priced_s = o.result.extra_views->plan.motion_s;
  }
  if (o.judge_ms > 0) r.stage_ms["judge (physics, not in the cycle)"] = o.judge_ms;
  return r;
}

std::string short_name(const std::string& object) { return fs::path(object).filename().string(); }

// The grid the options name: objects x poses x levels x seeds, checked before anything runs.
std::vector<GridRun> eval_grid(const EvalOptions& opt, std::vector<std::string>& objects) {
  objects = expand_objects(opt.objects);
  std::vector<std::string> poses = split(opt.poses);
  for (const auto& p : poses)
    if (p != "flat" && p != "tilted" && p != "random")
      throw CLI::ValidationError("--poses", "expected flat, tilted or random, got '" + p + "'");
  if (poses.empty()) throw CLI::ValidationError("--poses", "no pose given");
  const std::vector<unsigned> seeds = parse_seeds(opt.seeds);
  const std::vector<double> levels = parse_levels(opt.levels);
  const unsigned long long runs = (unsigned long long)objects.size() * poses.size() * levels.size() * seeds.size();
  if (runs > kMaxEvalRuns)
    throw InputError("--objects x --poses x --error-levels x --seeds",
                     std::to_string(runs) + " runs, over the limit of " + std::to_string(kMaxEvalRuns));
  std::vector<GridRun> grid;
  for (const auto& o : objects)
    for (const auto& p : poses)
      for (double l : levels)
        for (unsigned s : seeds) grid.push_back({o, p, s, l});
  return grid;
}

// The calibration every run uses (written into the output when calibrated here), unless each
// calibrates itself.
std::optional<robot::Calibration> eval_calibration(const EvalOptions& opt, const fs::path& out) {
  if (!opt.calibration.empty()) return robot::read_calibration(opt.calibration);
  if (opt.calibrate != "once") return std::nullopt;
  robot::CycleLog log;
  std::printf("eval: calibrating the simulated rig (seed 1)\n");
  std::fflush(stdout);
  const robot::Calibration c = sim::calibrate_sim_rig(1, log);  // CalibrationError: exit 3, nothing run
  robot::write_calibration(out / "calibration.json", c);
  return c;
}

// One line of progress: a bar on a terminal, a line a run otherwise.
void print_progress(bool tty, int done, size_t total, int held, const GridRun& g, const EvalRecord& r) {
  if (tty) {
    const int width = 30, fill = int(width * double(done) / total);
    std::printf("\r[%s%s] %d/%zu held %d (%.1f%%)  %-40.40s", std::string(size_t(fill), '#').c_str(),
                std::string(size_t(width - fill), ' ').c_str(), done, total, held, 100.0 * held / done,
                (short_name(g.object) + " " + g.pose + " seed " + std::to_string(g.seed)).c_str());
  } else {
    std::printf("eval %d/%zu: %s %s seed %u level %g: %s\n", done, total, short_name(g.object).c_str(), g.pose.c_str(),
                g.seed, g.level, r.success ? "held" : (r.failure_stage + ": " + r.failure_reason).c_str());
  }
  std::fflush(stdout);
}

// Calls each(i) for i in 0 .. n-1 on `jobs` threads (0: the cores), each index once. The first
// exception stops the others from taking more and is rethrown.
void on_threads(size_t n, int jobs, const std::function<void(size_t)>& each) {
  std::atomic<size_t> next{0};
  std::mutex failed;
  std::exception_ptr failure;
  auto worker = [&] {
    for (size_t i = next++; i < n; i = next++) {
      try {
        each(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failed);
        if (!failure) failure = std::current_exception();
        next = n;
        return;
      }
    }
  };
  const int threads = jobs > 0 ? jobs : int(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int j = 0; j < threads; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

// Every run of the grid on `jobs` threads, each record in its grid place (so the results do not
// depend on the threads). The first error stops the others and is rethrown.
std::vector<EvalRecord> run_grid(const std::vector<GridRun>& grid, const std::map<std::string, sim::SimObject>& loaded,
                                 const sim::SimRunSpec& base, const EvalOptions& opt) {
  const bool tty = ::isatty(STDOUT_FILENO);
  std::vector<EvalRecord> records(grid.size());
  std::atomic<int> done{0}, held{0};
  std::mutex print;
  on_threads(grid.size(), opt.jobs, [&](size_t i) {
    const GridRun& g = grid[i];
    sim::SimRunSpec spec = base;
    spec.object = loaded.at(g.object);
    spec.pose = sim::pose_kind(g.pose);
    spec.seed = g.seed;
    spec.errors = sim::errors_at_level(g.level);
    robot::CycleLog log;
    const sim::SimRunOutcome o = sim::run_sim_cycle(spec, log);
    records[i] = record_of(g, o, log, spec.model.beam_size);
    record_face_coverage(o, spec.object.mesh, records[i]);
    record_pad_evidence(o, spec.gripper, records[i]);
    const int d = ++done, h = held += records[i].success;
    std::lock_guard<std::mutex> lock(print);
    print_progress(tty, d, grid.size(), h, g, records[i]);
  });
  if (tty) std::printf("\n");
  return records;
}

// --scene-size: every scene of the grid on `jobs` threads, each record in its grid place.
std::vector<nlohmann::json> run_scene_grid(const std::vector<SceneGridRun>& grid,
                                           const std::map<std::string, sim::SimObject>& loaded,
                                           const sim::SimRunSpec& base, const EvalOptions& opt) {
  std::vector<nlohmann::json> records(grid.size());
  std::atomic<int> done{0}, cleared{0};
  std::mutex print;
  on_threads(grid.size(), opt.jobs, [&](size_t i) {
    const SceneGridRun& g = grid[i];
    sim::SceneRunSpec spec;
    for (const std::string& name : g.objects) spec.objects.push_back(loaded.at(name));
    spec.seed = g.seed;
    spec.errors = sim::errors_at_level(g.level);
    spec.calibration = base.calibration;
    spec.gripper = base.gripper;
    spec.model = base.model;
    spec.physics = base.physics;
    spec.keep_captures = false;
    robot::CycleLog log;
    try {
      records[i] = scene_record(g, sim::run_sim_scene(spec, log));
    } catch (const InputError& e) {
      // Only the layout throws InputError here (the options were checked before the grid ran).
      records[i] = unlaid_scene_record(g, e.what());
    }
    const int d = ++done, c = cleared += records[i]["cleared"].get<bool>();
    std::lock_guard<std::mutex> lock(print);
    std::printf("eval %d/%zu: %d objects seed %u level %g: %s (cleared %d of %d)\n", d, grid.size(), g.size, g.seed,
                g.level, records[i]["cleared"].get<bool>() ? "cleared" : records[i]["reason"].get<std::string>().c_str(), c,
                d);
    std::fflush(stdout);
  });
  return records;
}

std::vector<int> parse_scene_sizes(const std::string& text) {
  std::vector<int> sizes;
  for (const std::string& part : split(text)) {
    if (part.size() != 1 || part[0] < '2' || part[0] > '5')
      throw CLI::ValidationError("--scene-size", "expected objects per scene from 2 to 5, got '" + part + "'");
    sizes.push_back(part[0] - '0');
  }
  if (sizes.empty()) throw CLI::ValidationError("--scene-size", "no size given");
  return sizes;
}

// results.jsonl, summary.md (the command line that made it on top) and success.png.
std::string write_eval_report(const std::vector<EvalRecord>& records, const EvalOptions& opt, const fs::path& folder) {
  std::string results;
  for (const auto& r : records) results += r.to_json().dump() + "\n";
  std::ostringstream cmd;
  cmd << "beamgrasp eval --objects " << opt.objects << " --poses " << opt.poses << " --seeds " << opt.seeds
      << " --error-levels " << opt.levels << (opt.no_physics ? " --no-physics" : "")
      << option_line(opt.model, ModelOptionsFor::Run) << option_line(opt.views);
  const std::string md = summary_markdown(records, cmd.str());
  io::write_text_atomically((folder / "results.jsonl").string(), results);
  io::write_text_atomically((folder / "summary.md").string(), md);
  write_success_plot(records, folder / "success.png");
  return md;
}

void add_eval_options(CLI::App& sub, EvalOptions& opt) {
  sub.add_option("--objects", opt.objects, "Comma list: hexnut, bracket, the object set's names, 'set' (all of them), the household set's names, 'household' (all of them), "
                                           "mesh files, or folders of mesh files");
  sub.add_option("--poses", opt.poses, "Comma list of flat, tilted, random");
  sub.add_option("--seeds", opt.seeds, "Seeds: N, A-B, or a comma list of them");
  sub.add_option("--error-levels", opt.levels,
                 "Comma list of error levels: 0 none, 1 a real arm's (pose 0.1 mm 0.05 deg a move, hand-eye 0.5 mm "
                 "0.1 deg, laser frames 5 ms late), L: L times those");
  sub.add_option("--out", opt.out, "Output folder (written under a temporary name, then renamed)")->required();
  sub.add_option("--jobs", opt.jobs, "Runs at once (default: the cores); the results do not depend on it")
      ->check(CLI::Range(1, 64));
  sub.add_option("--calibration", opt.calibration, "Calibration file for every run (else --calibrate)");
  sub.add_option("--calibrate", opt.calibrate, "once: calibrate the simulated rig once (seed 1) for all runs; each: "
                                               "every run calibrates itself (seeded by its seed; slow)")
      ->check(CLI::IsMember({"once", "each"}));
  sub.add_option("--gripper", opt.gripper, "Gripper JSON (see plan --help)");
  add_model_options(sub, opt.model, ModelOptionsFor::Run);
  add_view_options(sub, opt.views);
  sub.add_flag("--no-physics", opt.no_physics, "Judge holds by rays from the pads only (no MuJoCo)");
  sub.add_option("--scene-size", opt.scene_sizes,
                 "Scenes of several objects (comma list of sizes, 2 to 5): each scene draws that many from --objects "
                 "by its seed, lays them out in a 160 mm disc and clears the table (run --objects); --poses is not "
                 "used. summary.md gives the clearance rate and the per-attempt success by scene size");
  sub.add_option("--scenes", opt.scenes, "With --scene-size: K scenes a size (seeds 1-K; else --seeds)")
      ->check(CLI::Range(1, 100000));
  sub.add_option("--min-success", opt.min_success, "Exit 3 when the overall success rate (with --scene-size: the clearance rate) is under this (0-1)")
      ->check(CLI::Range(0.0, 1.0));
}

// eval --scene-size: the clearing loop over scenes drawn from the objects.
ExitStatus eval_scenes(const EvalOptions& opt) {
  const std::vector<std::string> pool = expand_objects(opt.objects);
  const std::vector<int> sizes = parse_scene_sizes(opt.scene_sizes);
  std::vector<unsigned> seeds;
  if (opt.scenes > 0)
    for (int k = 1; k <= opt.scenes; ++k) seeds.push_back(unsigned(k));
  else
    seeds = parse_seeds(opt.seeds);
  const std::vector<SceneGridRun> grid = scene_grid(pool, sizes, seeds, parse_levels(opt.levels));
  std::map<std::string, sim::SimObject> loaded;
  for (const auto& o : pool) loaded.emplace(o, sim::sim_object(o));
  sim::SimRunSpec base;
  if (!opt.gripper.empty()) base.gripper = io::read_gripper(opt.gripper);
  std::vector<fs::path> inputs(pool.begin(), pool.end());
  inputs.insert(inputs.end(), {opt.gripper, opt.calibration});
  io::OutputFolder folder(opt.out, {"results.jsonl"}, inputs);
  base.calibration = eval_calibration(opt, folder.path());
  base.model = model_choice(opt.model);
  base.physics = !opt.no_physics;
  const std::vector<nlohmann::json> records = run_scene_grid(grid, loaded, base, opt);
  std::string results;
  for (const auto& r : records) results += r.dump() + "\n";
  std::ostringstream cmd;
  cmd << "beamgrasp eval --objects " << opt.objects << " --scene-size " << opt.scene_sizes
      << (opt.scenes > 0 ? " --scenes " + std::to_string(opt.scenes) : " --seeds " + opt.seeds) << " --error-levels "
      << opt.levels << (opt.no_physics ? " --no-physics" : "") << option_line(opt.model, ModelOptionsFor::Run);
  const std::string md = scene_summary_markdown(records, cmd.str());
  io::write_text_atomically((folder.path() / "results.jsonl").string(), results);
  io::write_text_atomically((folder.path() / "summary.md").string(), md);
  folder.commit();
  std::printf("%s", md.c_str());
  std::printf("\nwrote %s/results.jsonl, summary.md\n", folder.target().c_str());
  int cleared = 0, laid_out = 0;
  for (const auto& r : records) {
    cleared += r["cleared"].get<bool>();
    laid_out += r.value("laid_out", true);
  }
  if (laid_out < int(records.size()))
    std::fprintf(stderr, "eval: %d of %zu scenes could not be laid out in the disc (summary.md lists them; not counted)\n",
                 int(records.size()) - laid_out, records.size());
  if (laid_out == 0) {
    std::fprintf(stderr, "eval: --objects: no scene of these objects could be laid out in the disc\n");
    return ExitStatus::BadInput;
  }
  const double rate = double(cleared) / double(laid_out);
  if (opt.min_success >= 0 && rate < opt.min_success) {
    std::fprintf(stderr, "eval: clearance rate %.1f%% is under --min-success %.1f%%\n", 100 * rate, 100 * opt.min_success);
    return ExitStatus::Pipeline;
  }
  return ExitStatus::Ok;
}

}  // namespace

std::function<ExitStatus()> add_eval_command(CLI::App& app) {
  auto opt = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand(
      "eval", "Run the whole simulated cycle over objects x poses x seeds x error levels and report the pick success "
              "rate (Wilson 95%), the failures by stage and reason, and the times. Writes DIR/results.jsonl, "
              "DIR/summary.md, DIR/success.png. Exits 0, or 3 when the rate is under --min-success.");
  add_eval_options(*sub, *opt);
  return [opt]() {
    if (!opt->scene_sizes.empty()) return eval_scenes(*opt);
    std::vector<std::string> objects;
    const std::vector<GridRun> grid = eval_grid(*opt, objects);
    // Every object is read (and decomposed) once, before any run: a bad file fails at once.
    std::map<std::string, sim::SimObject> loaded;
    for (const auto& o : objects) loaded.emplace(o, sim::sim_object(o));
    sim::SimRunSpec base;
    if (!opt->gripper.empty()) base.gripper = io::read_gripper(opt->gripper);
    std::vector<fs::path> inputs(objects.begin(), objects.end());
    inputs.insert(inputs.end(), {opt->gripper, opt->calibration});
    io::OutputFolder folder(opt->out, {"results.jsonl"}, inputs);
    base.calibration = eval_calibration(*opt, folder.path());
    base.model = model_choice(opt->model);
    base.physics = !opt->no_physics;
    base.look = look_again(opt->views);
    const std::vector<EvalRecord> records = run_grid(grid, loaded, base, *opt);
    const std::string md = write_eval_report(records, *opt, folder.path());
    folder.commit();  // the new folder replaces the old one whole
    std::printf("%s", md.c_str());
    std::printf("\nwrote %s/results.jsonl, summary.md, success.png\n", folder.target().c_str());
    const double rate = overall_success(records);
    if (opt->min_success >= 0 && rate < opt->min_success) {
      std::fprintf(stderr, "eval: success rate %.1f%% is under --min-success %.1f%%\n", 100 * rate, 100 * opt->min_success);
      return ExitStatus::Pipeline;
    }
    return ExitStatus::Ok;
  };
}

}  // namespace beamgrasp::app
