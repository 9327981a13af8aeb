// omnitraj bench feasibility: the feasibility loop measured on the hard suite (`omnitraj
// suite`, docs/suite.md). Every problem is planned with each attitude map twice, with the loop
// off (settings.feasibility_rounds = 0) and on (the problem's settings), the two runs
// alternating `--repeats` times so that machine noise falls on both alike; each run is judged
// by the planner's dense check and by the independent check. Prints, by family and map, the
// verified counts off and on, then the median rounds and the time ratio on/off for the runs
// verified by the first solve (the loop must cost nothing there) and for those it rescued.
// Exit 0; the numbers are the result.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/name_list.hpp"
#include "app/output_path.hpp"
#include "attitude/attitude_map.hpp"
#include "bench/hard_suite.hpp"
#include "core/error.hpp"
#include "io/json_file.hpp"
#include "io/trajectory_writer.hpp"
#include "planner/planner.hpp"
#include "verify/independent_check.hpp"

namespace omnitraj::cli {
namespace {

using nlohmann::json;

struct FeasibilityBenchArgs {
  std::uint64_t seed = 1;
  int count = 60;
  std::string family = "all";
  std::string maps = "all";
  int repeats = 1;
  std::string jsonl;
  bool quiet = false;
};

struct Run1 {
  bool verified = false, independent_ok = false;
  int rounds = 1, iterations = 0;
  double ms = 0.0;  // plan(): every round's solve and check; the median over the repeats
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One plan of `spec`, timed, and both checks of its result.
Run1 plan_once(const ProblemSpec& spec) {
  Planner planner(spec);
  const auto t0 = std::chrono::steady_clock::now();
  const PlanResult r = planner.plan();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  Run1 out;
  out.verified = r.usable();
  out.independent_ok =
      testing::independent_check(trajectory_to_json(r, planner.model(), 0.01), spec).ok();
  out.rounds = std::max<int>(1, static_cast<int>(r.feasibility.rounds.size()));
  out.iterations = r.summary.iterations;
  out.ms = ms;
  return out;
}

// Off and on, alternating; the first repeat's verdicts (the planner is deterministic).
std::pair<Run1, Run1> plan_both(const ProblemSpec& on_spec, int repeats) {
  ProblemSpec off_spec = on_spec;
  off_spec.settings.feasibility_rounds = 0;
  Run1 off, on;
  std::vector<double> off_ms, on_ms;
  for (int k = 0; k < repeats; ++k) {
    const Run1 a = plan_once(off_spec), b = plan_once(on_spec);
    if (k == 0) off = a, on = b;
    off_ms.push_back(a.ms);
    on_ms.push_back(b.ms);
  }
  off.ms = median(off_ms);
  on.ms = median(on_ms);
  return {off, on};
}

}  // namespace

Run add_bench_feasibility_command(CLI::App& bench) {
  auto* cmd = bench.add_subcommand(
      "feasibility",
      "The feasibility loop on the hard suite: verified by family and attitude map with the "
      "loop off and on, its rounds, and its time cost");
  auto a = std::make_shared<FeasibilityBenchArgs>();
  cmd->add_option("--seed", a->seed, "suite seed")->capture_default_str();
  cmd->add_option("--count", a->count, "suite problems (omnitraj suite --count)")
      ->capture_default_str();
  cmd->add_option("--family", a->family, "suite families: all or a comma list")
      ->capture_default_str();
  cmd->add_option("--maps", a->maps, "attitude maps: all or a comma list")
      ->capture_default_str();
  cmd->add_option("--repeats", a->repeats,
                  "timed off/on pairs per problem and map (times are their medians)")
      ->capture_default_str();
  cmd->add_option("--jsonl", a->jsonl, "write one JSON row per problem and map to this file");
  cmd->add_flag("-q,--quiet", a->quiet, "print the tables only");

  return [a]() {
    if (a->count < 1 || a->count > 100000)
      throw InputError("", "--count", fmt::format("must be in [1, 100000] (got {})", a->count));
    if (a->repeats < 1 || a->repeats > 1000)
      throw InputError("", "--repeats", fmt::format("must be in [1, 1000] (got {})", a->repeats));
    std::vector<std::string> families;
    try {
      families = parse_suite_families(a->family);
    } catch (const SuiteError& e) {
      throw InputError("", "--family", e.what());
    }
    const std::vector<std::string> maps =
        names_from({a->maps}, attitude_maps(), "--maps");
    if (!a->jsonl.empty()) check_output_path(a->jsonl, "--jsonl");

    std::vector<SuiteProblem> suite;
    try {
      suite = make_hard_suite(families, a->seed, a->count);
    } catch (const SuiteError& e) {
      throw InputError("", "--count", e.what());
    }
    if (!a->quiet)
      std::cout << fmt::format(
          "omnitraj bench feasibility: {} suite problems (seed {}, {}) x attitude maps {}, "
          "loop off and on, {} timed pair(s) each\n",
          suite.size(), a->seed, fmt::join(families, ","), fmt::join(maps, ", "), a->repeats);

    struct Cell {
      int total = 0, off = 0, on = 0, on_independent = 0, false_claims = 0;
    };
    std::map<std::pair<std::string, std::string>, Cell> cells;  // (family, map)
    std::map<std::string, Cell> per_map;
    std::vector<double> first_ratio, rescued_ratio, rescued_rounds;
    int recertified = 0;
    int first_same_iterations = 0, first_runs = 0, lost = 0;
    std::vector<std::string> failures;
    std::string rows;
    const std::size_t runs = suite.size() * maps.size();
    std::size_t done = 0;
    for (const SuiteProblem& s : suite)
      for (const std::string& m : maps) {
        ProblemSpec spec = s.problem;
        spec.settings.attitude_map = m;
        const auto [off, on] = plan_both(spec, a->repeats);
        for (Cell* c : {&cells[{s.family, m}], &per_map[m]}) {
          ++c->total;
          c->off += off.verified;
          c->on += on.verified;
          c->on_independent += on.independent_ok;
          c->false_claims += (on.verified && !on.independent_ok) +
                             (off.verified && !off.independent_ok);
        }
        if (off.verified && on.rounds == 1) {
          ++first_runs;
          first_ratio.push_back(on.ms / off.ms);
          first_same_iterations += on.iterations == off.iterations;
        } else if (off.verified && on.verified) {
          ++recertified;  // the certificate refuted the first solve; a later round holds
        } else if (!off.verified && on.verified) {
          rescued_ratio.push_back(on.ms / off.ms);
          rescued_rounds.push_back(on.rounds);
        }
        lost += off.verified && !on.verified;
        if (!on.verified)
          failures.push_back(fmt::format("{} ({}): not verified after {} rounds", s.name, m,
                                         on.rounds));
        json row = {{"problem", s.name},          {"family", s.family},
                    {"label", s.label},           {"attitude_map", m},
                    {"verified_off", off.verified}, {"verified_on", on.verified},
                    {"independent_ok_off", off.independent_ok},
                    {"independent_ok_on", on.independent_ok},
                    {"rounds", on.rounds},        {"iterations_off", off.iterations},
                    {"iterations_on", on.iterations}, {"ms_off", off.ms}, {"ms_on", on.ms}};
        rows += row.dump() + "\n";
        ++done;
        if (!a->quiet && (done % 30 == 0 || done == runs))
          std::cerr << fmt::format("  ... {} of {} problem x map pairs\n", done, runs);
      }
    if (!a->jsonl.empty()) write_file_atomically(a->jsonl, rows);

    std::cout << fmt::format("{:14} {:14} {:>9} {:>9} {:>12}\n", "family", "map", "loop off",
                             "loop on", "independent");
    const auto line = [](const std::string& f, const std::string& m, const Cell& c) {
      return fmt::format("{:14} {:14} {:>9} {:>9} {:>12}\n", f, m,
                         fmt::format("{}/{}", c.off, c.total), fmt::format("{}/{}", c.on, c.total),
                         fmt::format("{}/{}", c.on_independent, c.total));
    };
    for (const std::string& f : families)
      for (const std::string& m : maps) std::cout << line(f, m, cells[{f, m}]);
    int false_claims = 0;
    for (const std::string& m : maps) {
      std::cout << line("all", m, per_map[m]);
      false_claims += per_map[m].false_claims;
    }
    std::cout << fmt::format(
        "verified by the first solve: {} runs, {} with the same iterations on and off; time "
        "on/off: median {:.3f}\n",
        first_runs, first_same_iterations, median(first_ratio));
    std::cout << fmt::format(
        "verified by the first solve, refuted between samples by the certificate and "
        "re-solved: {} runs\n", recertified);
    std::cout << fmt::format(
        "rescued by the loop: {} runs, median rounds {}, time on/off (the failing single "
        "solve): median {:.2f}\n",
        rescued_ratio.size(), median(rescued_rounds), median(rescued_ratio));
    std::cout << fmt::format(
        "verified off but not on: {}; claimed verified but rejected by the independent "
        "check: {}\n",
        lost, false_claims);
    for (const std::string& f : failures) std::cout << "  " << f << "\n";
    return 0;
  };
}

OMNITRAJ_SUBCOMMAND("bench", 30, add_bench_feasibility_command);

}  // namespace omnitraj::cli
