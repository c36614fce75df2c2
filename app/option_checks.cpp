#include "app/option_checks.hpp"

#include <cmath>
#include <string>

namespace beamgrasp::app {

namespace {

// Empty description: the help keeps showing the option's own range.
CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        double x = 0;
        if (!CLI::detail::lexical_cast(value, x)) return {};  // the type check reports it
        if (!std::isfinite(x)) return "value " + value + " is not a finite number";
        return {};
      },
      "");
}

void walk(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    if (o->get_type_name().rfind("FLOAT", 0) == 0 || o->get_type_name().rfind("[FLOAT", 0) == 0)
      o->check(finite_number());
  }
  for (CLI::App* sub : app.get_subcommands({})) walk(*sub);
}

}  // namespace

void require_finite_numbers(CLI::App& app) { walk(app); }

}  // namespace beamgrasp::app
