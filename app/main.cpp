// beamgrasp: model and grasp an unknown object from a wrist camera and a wrist line laser.
#include <iostream>
#include <map>
#include <string>

#include <spdlog/spdlog.h>

#include "app/commands.hpp"
#include "app/option_checks.hpp"
#include "engine/core/printable_text.hpp"
#include "engine/core/process_memory.hpp"
#include "kernels/dispatch.hpp"
#include "base/error.hpp"

namespace {

using namespace beamgrasp::app;
using beamgrasp::ExitStatus;

// The option a user typed for a setting the library names in an InputError (its `where`); any
// other `where` (a file, a key of a file) is shown as it is. The only place that knows both names.
std::string option_named(const std::string& where) {
  static const std::map<std::string, std::string> options = {
      {"output path", "--out"},
      {"ImportSettings::up", "--up"},
      {"ImportSettings::box", "--box"},
      {"ImportSettings::scale", "--scale"},
      {"ImportSettings::leave_out", "--leave-out"},
      {"ImportSettings::only", "--only"},
  };
  const auto it = options.find(where);
  return it == options.end() ? where : it->second;
}

// CLI11 reports an unknown first word as "A subcommand is required": name it instead.
bool unknown_subcommand(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  if (!app.get_subcommands([&](CLI::App* s) { return s->check_name(argv[1]); }).empty()) return false;
  std::string names;
  for (CLI::App* s : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + s->get_name();
  std::cerr << "error: unknown subcommand '" << beamgrasp::printable(argv[1], 200) << "' (one of: " << names << ")\n";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  beamgrasp::keep_freed_memory();  // engine/core/process_memory.hpp: no page faults for buffers freed and taken again
  CLI::App app{"beamgrasp: model and grasp an unknown object (Bone, Lambert and Edwards)"};
  app.footer(
      "Exit status: 0 success, 1 bad input (the message names the file, key or value), 2 bad usage,\n"
      "3 the pipeline could not go on (e.g. no grasp found, the pick did not hold), 4 internal error,\n"
      "5 the robot refused a motion or faulted (the message names the command and says whether the stop\n"
      "was confirmed: \"stop NOT confirmed\" means power the arm down).");
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Log debug messages (the active kernel variant among them)");
  app.add_flag_callback("--kernels", [] {
    const beamgrasp::kernels::KernelSet& active = beamgrasp::kernels::active_kernels();  // throws for a bad one
    const beamgrasp::kernels::KernelSet* sets;
    const int n = beamgrasp::kernels::supported_kernel_sets(&sets);
    std::cout << "active: " << active.name << " " << beamgrasp::kernels::active_kernels_note()
              << "\nsupported:";
    for (int i = 0; i < n; ++i) std::cout << " " << sets[i].name;
    std::cout << "\n";
    throw CLI::Success();
  }, "Print the active and supported kernel variants (BEAMGRASP_KERNELS forces one) and exit");
  std::map<CLI::App*, std::function<ExitStatus()>> runners;
  auto reg = [&](std::function<ExitStatus()> run) { runners[app.get_subcommands({}).back()] = std::move(run); };
  reg(add_capture_command(app));
  reg(add_model_command(app));
  reg(add_plan_command(app));
  reg(add_run_command(app));
  reg(add_views_command(app));
  reg(add_calibrate_command(app));
  reg(add_eval_command(app));
  reg(add_import_command(app));
  reg(add_loo_command(app));
  reg(add_bench_command(app));
  require_finite_numbers(app);
  // One catch for the whole family (base/error.hpp): each error carries its exit status.
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      if (unknown_subcommand(app, argc, argv)) return int(ExitStatus::Usage);
      const int code = app.exit(e);
      return int(code == 0 ? ExitStatus::Ok : ExitStatus::Usage);
    }
    spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info);
    spdlog::debug("kernels: {} {}", beamgrasp::kernels::active_kernels().name, beamgrasp::kernels::active_kernels_note());
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return int(run());
  } catch (const beamgrasp::InputError& e) {
    // The library names the setting at fault; the user typed an option.
    std::cerr << "error: " << beamgrasp::printable(option_named(e.where()) + ": " + e.detail()) << "\n";
    return int(e.exit_status());
  } catch (const beamgrasp::Error& e) {
    // Messages carry input text (paths, keys, parser complaints): escaped and capped, one line.
    std::cerr << "error: " << beamgrasp::printable(e.what()) << "\n";
    return int(e.exit_status());
  } catch (const CLI::Error& e) {
    std::cerr << "error: " << beamgrasp::printable(e.what()) << "\n";
    return int(ExitStatus::Usage);
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << beamgrasp::printable(e.what()) << "\n";
    return int(ExitStatus::Internal);
  }
  return int(ExitStatus::Usage);
}
