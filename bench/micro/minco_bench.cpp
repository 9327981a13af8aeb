// minco/<order>/<pieces>: one MINCO round trip with 6 columns, as the objective does it per
// evaluation: generate (fill, factorise, solve), energy, add_energy_gradient and propagate
// (the transposed solve and the duration gradient). Counter: ns_per_piece.
//
// yardstick/minco_s4_3col/100: the same round trip with s = 4 and 3 columns, GCOPTER's MINCO
// problem, 100 pieces, sweeping the whole band (Minco::Sweep::band, as GCOPTER does and as
// every MINCO here did before 2026-12-21): the reference workload "G" every other row is read
// against (a ratio measured in one run means something on any machine; bench/micro/ratios.py
// prints them). It must not get faster when the library does, or G would shrink with it.
#include <benchmark/benchmark.h>

#include <random>

#include <fmt/format.h>

#include "math/minco.hpp"

namespace omnitraj::bench {
namespace {

void minco_bench(benchmark::State& state, int order, int kColumns, Minco::Sweep sweep) {
  const int pieces = static_cast<int>(state.range(0));
  std::mt19937 rng(7u + 31u * order + pieces);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), duration(0.5, 1.5);
  Minco::RowMat head(order, kColumns), tail(order, kColumns), points(pieces - 1, kColumns);
  for (int r = 0; r < order; ++r)
    for (int c = 0; c < kColumns; ++c) head(r, c) = unit(rng), tail(r, c) = unit(rng);
  // A path that moves on by about a metre per piece, as the corridor problems do.
  for (int r = 0; r + 1 < pieces; ++r)
    for (int c = 0; c < kColumns; ++c) points(r, c) = (c == 0 ? r + 1.0 : 0.0) + 0.3 * unit(rng);
  VecX T(pieces);
  for (int i = 0; i < pieces; ++i) T[i] = duration(rng);

  Minco minco;
  minco.configure(order, pieces, kColumns, sweep);
  minco.set_boundary(head, tail);
  Minco::RowMat gc(2 * order * pieces, kColumns), gq(pieces - 1, kColumns);
  VecX gT(pieces);
  for (auto _ : state) {
    minco.generate(points, T);
    gc.setZero();
    gT.setZero();
    double J = minco.energy();
    minco.add_energy_gradient(gc, gT);
    minco.propagate(gc, gT, gq);
    benchmark::DoNotOptimize(J);
    benchmark::DoNotOptimize(gq.data());
    benchmark::DoNotOptimize(gT.data());
    benchmark::ClobberMemory();
  }
  // Inverted iteration-invariant rate of pieces * 1e-9: CPU nanoseconds per piece.
  state.counters["ns_per_piece"] = benchmark::Counter(
      pieces * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

const bool registered = [] {
  benchmark::RegisterBenchmark("yardstick/minco_s4_3col", minco_bench, 4, 3, Minco::Sweep::band)
      ->Arg(100)
      ->Unit(benchmark::kMicrosecond);
  for (int order : {2, 3, 4})
    benchmark::RegisterBenchmark(fmt::format("minco/{}", order).c_str(), minco_bench, order, 6,
                                 Minco::Sweep::pattern)
        ->Arg(10)
        ->Arg(100)
        ->Arg(1000)
        ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
}  // namespace omnitraj::bench
