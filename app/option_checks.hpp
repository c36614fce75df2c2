// The validation layer for command-line numbers. Every floating-point option of every subcommand is
// checked for finiteness where it enters: CLI11's Range lets NaN through (NaN compares false with
// both bounds), and a NaN that reaches the renderer trips an Embree assertion. One walk over the
// whole app covers the commands added later too.
#pragma once

#include <CLI/CLI.hpp>

namespace beamgrasp::app {

// Adds a finiteness check to every option (in `app` and all its subcommands) whose type is FLOAT.
// Run it after every subcommand is registered and before parsing.
void require_finite_numbers(CLI::App& app);

}  // namespace beamgrasp::app
