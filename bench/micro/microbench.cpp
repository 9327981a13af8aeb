// The entry point of omnitraj-microbench; the benchmarks register themselves from
// objective_bench.cpp, minco_bench.cpp, frontend_bench.cpp and pool_bench.cpp. See
// bench/README.md.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
