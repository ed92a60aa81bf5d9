// The main() of every eelab benchmark program: the program's run-time registrations
// (register_benchmarks(), bench/bench_common.hpp), then Google Benchmark's flags and runs.
#include "bench/bench_common.hpp"

int main(int argc, char** argv) {
  eelab::bench::register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
