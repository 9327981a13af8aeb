// omnitraj bench replan [--count N] [--at U] [--budget S]: replanning on the hard suite
// (bench/hard_suite.hpp). Each problem is planned; its plan is then replanned at U x its
// duration toward the same goal through the same corridor, warm-started and cold (the order
// alternating), each within the budget: the share verified, the latency p50 / p99 and the
// median iterations of each, in one run (docs/performance.md).
#include <iostream>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "bench/hard_suite.hpp"
#include "core/error.hpp"
#include "fly/flight_log.hpp"
#include "planner/replan.hpp"

namespace omnitraj::cli {

Run add_bench_replan_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "replan", "Replans on the hard suite: warm against cold, latency and iterations");
  struct Args {
    int count = 60;
    std::uint64_t seed = 1;
    double at = 0.3;
    double budget = 1.0;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--count", a->count, "suite problems")->capture_default_str();
  cmd->add_option("--seed", a->seed, "the suite's seed")->capture_default_str();
  cmd->add_option("--at", a->at, "where on each plan the replan starts, a share of its duration")
      ->capture_default_str();
  cmd->add_option("--budget", a->budget, "s of wall time per replan")->capture_default_str();

  return [a]() {
    if (!(a->at >= 0.0 && a->at < 1.0)) throw InputError("", "--at", "must be in [0, 1)");
    if (!(a->budget > 0.0)) throw InputError("", "--budget", "must be > 0 s");
    std::vector<SuiteProblem> suite;
    try {
      suite = make_hard_suite(suite_families(), a->seed, a->count);
    } catch (const SuiteError& e) {
      throw InputError("", "--count", e.what());
    }
    struct Side {
      std::vector<double> latency, iterations;
      int verified = 0;
    } warm, cold;
    int planned = 0;
    std::vector<double> ratio;
    for (std::size_t i = 0; i < suite.size(); ++i) {
      Planner planner(suite[i].problem);
      const PlanResult first = planner.plan();
      if (!first.usable()) continue;
      ++planned;
      ReplanOptions o;
      o.t0 = a->at * first.trajectory.duration();
      o.budget = a->budget;
      ReplanResult r[2];
      for (int k = 0; k < 2; ++k) {
        const bool is_warm = (k == 0) == (i % 2 == 0);  // alternate which goes first
        o.warm = is_warm;
        r[is_warm ? 0 : 1] = replan(first.trajectory, suite[i].problem, o);
      }
      for (int k = 0; k < 2; ++k) {
        Side& s = k == 0 ? warm : cold;
        s.latency.push_back(r[k].latency_ms);
        s.iterations.push_back(r[k].plan.summary.iterations);
        s.verified += r[k].plan.usable();
      }
      if (r[1].plan.summary.iterations > 0)
        ratio.push_back(double(r[0].plan.summary.iterations) / r[1].plan.summary.iterations);
    }
    std::cout << fmt::format(
        "omnitraj bench replan: {} suite problems, {} planned and verified, each replanned at "
        "{:g} of its duration (budget {:g} s)\n",
        suite.size(), planned, a->at, a->budget);
    for (int k = 0; k < 2; ++k) {
      const Side& s = k == 0 ? warm : cold;
      std::cout << fmt::format(
          "  {}: verified {} of {}, latency p50 {:.2f} ms p99 {:.2f} ms, iterations median {:g}\n",
          k == 0 ? "warm" : "cold", s.verified, planned, quantile(s.latency, 0.5),
          quantile(s.latency, 0.99), quantile(s.iterations, 0.5));
    }
    std::cout << fmt::format("  iterations warm / cold: ratio of the medians {:.2f}, median of "
                             "the ratios {:.2f}\n",
                             quantile(warm.iterations, 0.5) / std::max(1.0, quantile(cold.iterations, 0.5)),
                             quantile(ratio, 0.5));
    return 0;
  };
}

OMNITRAJ_SUBCOMMAND("bench", 45, add_bench_replan_command);

}  // namespace omnitraj::cli
