// The benchmarks run in the process the program sets up (engine/core/process_memory.hpp), so they time
// what `beamgrasp` runs.
#include <benchmark/benchmark.h>

#include "engine/core/process_memory.hpp"

int main(int argc, char** argv) {
  beamgrasp::keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
