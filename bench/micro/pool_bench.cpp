// pool/handoff/<threads>: wall-clock time of one PiecePool::run over 80 pieces that do almost
// nothing, so what is timed is the hand-off itself: waking the workers, and the caller
// learning that their blocks are done. The objective pays it once per evaluation.
#include <benchmark/benchmark.h>

#include <vector>

#include "problem/piece_pool.hpp"

namespace omnitraj::bench {
namespace {

void pool_handoff(benchmark::State& state) {
  PiecePool pool(static_cast<int>(state.range(0)));
  std::vector<double> out(80, 0.0);
  for (auto _ : state) {
    pool.run(80, [&](int begin, int end) {
      for (int i = begin; i < end; ++i) out[static_cast<std::size_t>(i)] += 1.0;
    });
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}

const bool registered = [] {
  benchmark::RegisterBenchmark("pool/handoff", pool_handoff)
      ->Arg(1)
      ->Arg(2)
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
}  // namespace omnitraj::bench
