// objective/<attitude_map>/<pieces>: one TrajectoryObjective::evaluate(x, g) (value and
// gradient) on the chamfered-box corridor of bench_problems.hpp, s = 4, kappa = 16, the paper's
// vehicle and terms, at the planner's initial guess perturbed so that some corridor and limit
// samples are active (as they are during a solve). Counters: ns_per_piece, the fraction of
// samples where any / the corridor / a limit term is active, and the mean planes per polytope.
#include <benchmark/benchmark.h>

#include <exception>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "bench/micro/bench_problems.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/random_map.hpp"
#include "planner/planner.hpp"
#include "problem/constraint_problem.hpp"

namespace omnitraj::bench {
namespace {

constexpr int kOrder = 4;
constexpr int kSamples = 16;
// The perturbation of the initial guess (durations as guessed): Gaussian noise on the hull
// weights xi, and each joint attitude turned by a random rotation vector, the same physical
// turn for every attitude map (noise on sigma itself would mean a different turn per map).
// The guess already exceeds the speed limit at about half the samples (its durations are
// length / limit); the noise brings the body to the walls at some.
constexpr double kXiNoise = 0.03;
constexpr double kTurnNoise = 0.1;  // rad, per axis

struct ActiveFractions {
  double any = 0.0, corridor = 0.0, limits = 0.0;
};

// At the objective's own samples t_ij = (j / kappa) T_i: which terms are non-zero.
ActiveFractions active_fractions(Planner& planner, const VecX& x) {
  const ProblemModel& m = planner.model();
  const Trajectory traj = planner.trajectory_of(x);
  const int kappa = m.spec.settings.samples_per_piece;
  StateGradient scratch;
  ActiveFractions a;
  long samples = 0;
  double t0 = 0.0;
  for (int i = 0; i < traj.pieces(); ++i) {
    const double T = traj.durations()[i];
    for (int j = 0; j <= kappa; ++j) {
      SampleState s = traj.sample(t0 + T * j / kappa);
      s.piece = i;  // the end sample belongs to piece i, not to the one starting there
      s.polytope = m.layout.piece_polytope[i];
      bool any = false, corridor = false, limit = false;
      for (const Term& term : m.terms) {
        if (!term.enabled) continue;
        scratch.setZero();
        if (term.penalty->evaluate(s, 1.0, scratch) <= 0.0) continue;
        any = true;
        (term.type == "corridor" ? corridor : limit) = true;
      }
      a.any += any, a.corridor += corridor, a.limits += limit;
      ++samples;
    }
    t0 += T;
  }
  a.any /= samples, a.corridor /= samples, a.limits /= samples;
  return a;
}

struct ObjectiveCase {
  std::unique_ptr<Planner> planner;
  VecX x;
  ActiveFractions active;
  double planes = 0.0;  // mean planes per (shrunk) box
  std::string error;    // why the case cannot be timed, if it cannot
};

ObjectiveCase make_case(const std::string& map, int pieces, int threads) {
  ObjectiveCase c;
  ProblemSpec spec = corridor_problem(pieces, map, kOrder, kSamples);
  spec.settings.threads = threads;
  c.planner = std::make_unique<Planner>(std::move(spec));
  const ProblemModel& m = c.planner->model();
  if (m.layout.pieces != pieces) {
    c.error = fmt::format("the corridor gives {} pieces, not {}", m.layout.pieces, pieces);
    return c;
  }
  for (const ConvexPolytope& P : m.corridor.shrunk) {
    if (P.size() != kPlanesPerBox) {
      c.error = fmt::format("make_polytope kept {} planes of a box, not {}", P.size(),
                            kPlanesPerBox);
      return c;
    }
    c.planes += P.size();
  }
  c.planes /= static_cast<double>(m.corridor.shrunk.size());

  const DecisionLayout& L = m.layout;
  c.x = c.planner->initial_guess();
  std::mt19937 rng(20240601u + pieces);
  std::normal_distribution<double> xi_noise(0.0, kXiNoise), turn_noise(0.0, kTurnNoise);
  for (int i = 0; i < L.sigma_offset; ++i) c.x[i] += xi_noise(rng);
  for (int j = 0; j + 1 < L.pieces; ++j) {
    const Vec3 sigma = c.x.segment<3>(L.sigma_offset + 3 * j);
    AttitudeState a;
    m.attitude->forward({sigma}, AttitudeOrder::second, a, nullptr);
    Vec3 turn;
    for (int k = 0; k < 3; ++k) turn[k] = turn_noise(rng);
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(Eigen::AngleAxisd(turn.norm(), turn.normalized())) *
        Eigen::Quaterniond(a.q[0], a.q[1], a.q[2], a.q[3]);
    c.x.segment<3>(L.sigma_offset + 3 * j) =
        m.attitude->from_quaternion(Vec4(q.w(), q.x(), q.y(), q.z()), sigma);
  }
  c.active = active_fractions(*c.planner, c.x);
  if (c.active.corridor <= 0.0 || c.active.limits <= 0.0)
    c.error = fmt::format("the perturbed guess activates corridor {:.3f}, limits {:.3f} of the "
                          "samples; both must be > 0",
                          c.active.corridor, c.active.limits);
  return c;
}

// Google Benchmark calls a case's function several times (to pick the iteration count, and
// once per repetition): build each planner and point once.
ObjectiveCase& cached_case(const std::string& map, int pieces, int threads = 1) {
  static std::map<std::tuple<std::string, int, int>, ObjectiveCase> cache;
  auto key = std::make_tuple(map, pieces, threads);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, make_case(map, pieces, threads)).first;
  return it->second;
}

// The timed loop: evaluate(x, g) per iteration, and ns_per_piece, an inverted
// iteration-invariant rate of pieces * 1e-9 (nanoseconds per piece of the benchmark's time).
void time_evaluations(benchmark::State& state, TrajectoryObjective& objective, const VecX& x,
                      int pieces) {
  VecX g(objective.dimension());
  for (auto _ : state) {
    double f = objective.evaluate(x, g);
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(g.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_piece"] = benchmark::Counter(
      pieces * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void objective_bench(benchmark::State& state, const std::string& map) {
  const int pieces = static_cast<int>(state.range(0));
  ObjectiveCase& c = cached_case(map, pieces);
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  TrajectoryObjective& objective = c.planner->objective();
  time_evaluations(state, objective, c.x, pieces);
  state.counters["active"] = c.active.any;
  state.counters["act_corridor"] = c.active.corridor;
  state.counters["act_limits"] = c.active.limits;
  state.counters["planes"] = c.planes;
  // Samples that skipped the attitude map (culled by the bounds), as a fraction.
  const int kappa = c.planner->model().spec.settings.samples_per_piece;
  state.counters["no_attitude"] =
      static_cast<double>(objective.samples_without_attitude()) / (pieces * (kappa + 1));
}

// objective_threads/<case>/<threads>: one evaluation with settings.threads, in wall-clock
// time (the workers' time is not the calling thread's CPU time), so that the rows for 1 and 2
// threads give the speed-up of one evaluation. Case 0 is objective/stereographic/100 (the
// point above); case k >= 1 is the problem `omnitraj bench paper` makes from its map of seed
// k, at the planner's initial guess.
ObjectiveCase& cached_paper_case(int seed, int threads) {
  static std::map<std::pair<int, int>, ObjectiveCase> cache;
  auto key = std::make_pair(seed, threads);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  ObjectiveCase c;
  try {
    const ObstacleMap map = paper_map(static_cast<std::uint64_t>(seed));
    FrontendOptions o;
    o.settings.threads = threads;
    FrontendResult fr = run_frontend(map, *map.start, *map.goal, o, paper_vehicle());
    c.planner = std::make_unique<Planner>(fr.problem);
    c.x = c.planner->initial_guess();
  } catch (const std::exception& e) {
    c.error = fmt::format("the paper's map {}: {}", seed, e.what());
  }
  return cache.emplace(key, std::move(c)).first->second;
}

void objective_threads_bench(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  ObjectiveCase& c =
      which == 0 ? cached_case("stereographic", 100, threads) : cached_paper_case(which, threads);
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  const int pieces = c.planner->model().layout.pieces;
  time_evaluations(state, c.planner->objective(), c.x, pieces);
  state.counters["pieces"] = pieces;
}

// constrained/jacobian/<pieces>: the hard-constrained form's residuals with their Jacobian
// (ConstraintProblem::constraints, stereographic) at the same point. Per piece it is far more
// work than the penalty form (a dense row per residual), so only at 10 pieces.
void constrained_bench(benchmark::State& state) {
  const int pieces = static_cast<int>(state.range(0));
  ObjectiveCase& c = cached_case("stereographic", pieces);
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  ConstraintProblem problem(c.planner->model());
  VecX r(problem.constraint_count());
  std::vector<double> jacobian(problem.jacobian_columns().size());
  for (auto _ : state) {
    bool ok = problem.constraints(c.x, r, jacobian.data());
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(jacobian.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_piece"] = benchmark::Counter(
      pieces * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["rows"] = static_cast<double>(problem.constraint_count());
}

const bool registered = [] {
  for (const char* map : {"stereographic", "euler_zyx", "lie_algebra"})
    benchmark::RegisterBenchmark(fmt::format("objective/{}", map).c_str(), objective_bench,
                                 std::string(map))
        ->Arg(10)
        ->Arg(100)
        ->Arg(1000)
        ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("objective_threads", objective_threads_bench)
      ->ArgsProduct({{0, 1}, {1, 2}})
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("constrained/jacobian", constrained_bench)
      ->Arg(10)
      ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
}  // namespace omnitraj::bench
