// omnitraj bench robustness: many random problems (bench/robustness_cases.hpp) planned with
// every attitude map, each run in its own child process with a deadline, counting what must
// never happen: crashes, hangs past the time limit, and trajectories reported usable that fail
// the independent check (verify/independent_check.hpp, which shares no evaluation code
// with the planner) or, on maps, touch an obstacle. Exit 0 when all three counts are 0.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/output_path.hpp"
#include "app/isolated_run.hpp"
#include "bench/robustness_cases.hpp"
#include "attitude/attitude_map.hpp"
#include "planner/diagnosis.hpp"
#include "problem/constraint_problem.hpp"
#include "core/error.hpp"
#include "planner/planner.hpp"
#include "frontend/map_certificate.hpp"
#include "frontend/map_check.hpp"
#include "io/json_file.hpp"
#include "io/trajectory_writer.hpp"
#include "solvers/solver.hpp"
#include "verify/independent_check.hpp"

namespace omnitraj::cli {
namespace {

using nlohmann::json;

struct RobustnessArgs {
  int cases = 10;  // per family
  std::uint64_t seed = 1;
  std::string family = "all";
  std::string solver = "lbfgs";
  double time_limit = 5.0;
  double feasibility_time = Settings{}.feasibility_time;
  int max_iterations = Settings{}.max_iterations;
  double grace = 10.0;
  int jobs = 1;
  std::string jsonl;
  bool quiet = false;
  double fine_check = 0.0;  // s: certified runs are checked again this densely (0: not)
};

// One planner run, in the child: everything it reports is a JSON object.
std::string plan_one(const RobustnessCase& c, const std::string& attitude_map, double fine) {
  json row;
  ProblemSpec spec = c.problem;
  spec.settings.attitude_map = attitude_map;
  std::unique_ptr<Planner> planner;
  try {
    planner = std::make_unique<Planner>(spec);
  } catch (const InputError& e) {
    row["outcome"] = "rejected";
    row["error"] = e.what();
    return row.dump();
  }
  const PlanResult r = planner->plan();
  const ProblemModel& model = planner->model();
  const json traj = trajectory_to_json(r, model, 0.01);
  const testing::IndependentReport ind = testing::independent_check(traj, spec, 0.01);
  row["outcome"] = r.usable() ? "verified" : "not_verified";
  row["status"] = to_string(r.summary.status);
  row["verified"] = r.usable();
  row["iterations"] = r.summary.iterations;
  row["evaluations"] = r.summary.evaluations;
  row["solve_time_ms"] = r.summary.time_ms;
  row["pieces"] = r.trajectory.pieces();
  row["duration"] = r.trajectory.duration();
  row["cost"] = traj["cost"];
  row["max_violation"] = traj["max_violation"];
  row["independent_ok"] = ind.ok();
  json failing = json::array();
  for (const auto& item : ind.items)
    if (!item.ok) failing.push_back(item.name);
  if (!ind.ok() && failing.empty()) failing.push_back(ind.failures.front());
  row["independent_failures"] = failing;
  bool certified = r.certified();
  std::string not_certified = r.usable() && !certified ? r.certificate.reason : "";
  if (c.map) {
    const MapChecker checker(*c.map, spec.vehicle.shape, MapCheckOptions{});
    const MapCheckReport m = checker.check(r.trajectory);
    row["collision_free"] = m.collision_free;
    row["min_clearance_m"] = m.min_clearance;
    if (certified) {  // the map between samples too
      const Certificate mc = certify_against_map(checker, model, r.trajectory);
      certified = mc.certified;
      if (!certified) not_certified = mc.reason;
    }
  }
  row["certified"] = certified && ind.ok();
  if (!not_certified.empty()) row["not_certified"] = not_certified;
  // A certified run checked again at `fine` s: the corridor and every term (a certified run
  // has a bound for each enabled one), and the map's obstacles.
  if (fine > 0.0 && row["certified"].get<bool>()) {
    const CheckReport dense = check_trajectory(model, r.trajectory, fine);
    bool ok = dense.ok;
    if (c.map) {
      MapCheckOptions o;
      o.dt = fine;
      ok = ok && MapChecker(*c.map, spec.vehicle.shape, o).check(r.trajectory).collision_free;
    }
    row["fine_check_ok"] = ok;
    row["fine_check_dt"] = fine;
  }
  const Diagnosis why = diagnose(r, model);
  if (!why.summary.empty()) {
    row["binding_term"] = why.binding_term;
    row["why"] = why.summary;
    bool infeasible = false;
    for (const std::string& fact : why.details)
      infeasible = infeasible || fact.find("no attitude fits") != std::string::npos;
    row["geometrically_infeasible"] = infeasible;
  }
  return row.dump();
}

struct Counts {
  int runs = 0, verified = 0, not_verified = 0, rejected = 0, no_corridor = 0;
  int crashes = 0, hangs = 0, false_safe = 0, over_time = 0;
  int certified = 0, fine_checked = 0, false_certified = 0;
  double max_wall_s = 0.0;
};

}  // namespace

Run add_bench_robustness_command(CLI::App& bench) {
  auto* cmd = bench.add_subcommand(
      "robustness",
      "Random maps, slots and start/goal pairs with every attitude map, each run isolated: "
      "counts crashes, hangs and false 'verified' claims (all must be 0)");
  auto a = std::make_shared<RobustnessArgs>();
  cmd->add_option("--cases", a->cases, "random problems per family")->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the first problem (then seed + 1, ...)")
      ->capture_default_str();
  cmd->add_option("--family", a->family, "map, slot or all")->capture_default_str();
  cmd->add_option("--solver", a->solver, "solver backend")->capture_default_str();
  cmd->add_option("--time-limit", a->time_limit, "solver time limit per run, s")
      ->capture_default_str();
  cmd->add_option("--feasibility-time", a->feasibility_time,
                  "no new round of the feasibility loop starts after this, s (lift it, with "
                  "--time-limit, for rows that do not depend on the machine's speed)")
      ->capture_default_str();
  cmd->add_option("--max-iterations", a->max_iterations,
                  "solver iterations per run (a run stopped by this rather than by the time "
                  "limit repeats exactly)")
      ->capture_default_str();
  cmd->add_option("--grace", a->grace,
                  "a run that takes longer than time limit + grace (set-up and check "
                  "included) is killed and counted as a hang, s")
      ->capture_default_str();
  cmd->add_option("--jobs", a->jobs, "runs at once (results do not depend on it)")
      ->capture_default_str();
  cmd->add_option("--jsonl", a->jsonl, "write one JSON row per run to this file");
  cmd->add_flag("-q,--quiet", a->quiet, "print the counts only");
  cmd->add_option("--fine-check", a->fine_check,
                  "check every certified run again with samples this many s apart (e.g. 1e-5; "
                  "0: not) and count the certified runs it rejects (must be 0)")
      ->capture_default_str();

  return [a]() {
    if (a->cases < 1 || a->cases > 100000)
      throw InputError("", "--cases", fmt::format("must be in [1, 100000] (got {})", a->cases));
    if (a->family != "all" && a->family != "map" && a->family != "slot")
      throw InputError("", "--family", "must be map, slot or all (got '" + a->family + "')");
    if (!solvers().contains(a->solver))
      throw InputError("", "--solver", solvers().unknown(a->solver));
    if (!(a->time_limit > 0.0 && a->time_limit <= 3600.0))
      throw InputError("", "--time-limit", "must be in (0, 3600] s");
    if (!(a->feasibility_time > 0.0 && a->feasibility_time <= 1e6))
      throw InputError("", "--feasibility-time", "must be in (0, 1e6] s");
    if (!(a->grace >= 0.0 && a->grace <= 3600.0))
      throw InputError("", "--grace", "must be in [0, 3600] s");
    if (a->jobs < 1 || a->jobs > 256) throw InputError("", "--jobs", "must be in [1, 256]");
    if (a->max_iterations < 1) throw InputError("", "--max-iterations", "must be >= 1");
    if (!(a->fine_check == 0.0 || (a->fine_check >= 1e-6 && a->fine_check <= 0.01)))
      throw InputError("", "--fine-check", "must be 0 (off) or in [1e-6, 0.01] s");
    if (!a->jsonl.empty()) check_output_path(a->jsonl, "--jsonl");

    Settings settings;
    settings.solver = a->solver;
    settings.time_limit = a->time_limit;
    settings.feasibility_time = a->feasibility_time;
    settings.max_iterations = a->max_iterations;
    std::vector<std::string> families;
    if (a->family == "all" || a->family == "map") families.push_back("map");
    if (a->family == "all" || a->family == "slot") families.push_back("slot");
    std::vector<std::string> maps;
    for (const auto& e : attitude_maps().entries()) maps.push_back(e.name);

    // Cases are made here, in the parent (the front end is deterministic and fast); each
    // planner run is one job.
    std::vector<RobustnessCase> cases;
    for (const std::string& f : families)
      for (int i = 0; i < a->cases; ++i)
        cases.push_back(make_robustness_case(f, a->seed + static_cast<std::uint64_t>(i), settings));
    struct Job {
      int case_index;
      std::string attitude_map;
    };
    std::vector<Job> job_list;
    std::vector<std::function<std::string()>> jobs;
    for (int k = 0; k < static_cast<int>(cases.size()); ++k) {
      if (!cases[k].error.empty()) continue;
      for (const std::string& m : maps) {
        job_list.push_back({k, m});
        const RobustnessCase* c = &cases[k];
        jobs.push_back([c, m, fine = a->fine_check]() { return plan_one(*c, m, fine); });
      }
    }
    if (!a->quiet)
      std::cout << fmt::format(
          "omnitraj bench robustness: {} problems ({}), {} runs with attitude maps {}, solver "
          "{}, time limit {} s, deadline {} s, {} at once\n",
          cases.size(), a->family, jobs.size(), fmt::join(maps, ", "), a->solver,
          a->time_limit, a->time_limit + a->grace, a->jobs);
    int done = 0;
    const auto outcomes = run_isolated(jobs, a->jobs, a->time_limit + a->grace, [&](int, const IsolatedOutcome&) {
      ++done;
      if (!a->quiet && (done % 10 == 0 || done == static_cast<int>(jobs.size())))
        std::cerr << fmt::format("  ... {} of {} runs\n", done, jobs.size());
    });

    Counts n;
    std::string rows;
    std::map<std::string, int> binding;
    for (int k = 0; k < static_cast<int>(cases.size()); ++k) {
      if (cases[k].error.empty()) continue;
      ++n.no_corridor;
      json row = {{"family", cases[k].family}, {"seed", cases[k].seed},
                  {"problem", cases[k].description}, {"outcome", "no_corridor"},
                  {"error", cases[k].error}};
      rows += row.dump() + "\n";
    }
    for (size_t j = 0; j < jobs.size(); ++j) {
      const RobustnessCase& c = cases[job_list[j].case_index];
      const IsolatedOutcome& o = outcomes[j];
      json row;
      if (o.kind == IsolatedOutcome::Kind::finished) {
        try {
          row = json::parse(o.output);
        } catch (const json::exception&) {
          row = {{"outcome", "crash"}, {"error", "unreadable result"}};
        }
      } else {
        row["outcome"] = o.kind == IsolatedOutcome::Kind::hung ? "hang" : "crash";
        row["error"] = o.describe();
      }
      row["family"] = c.family;
      row["seed"] = c.seed;
      row["problem"] = c.description;
      row["attitude_map"] = job_list[j].attitude_map;
      row["solver"] = a->solver;
      row["settings"] = {{"time_limit", a->time_limit},
                         {"feasibility_time", a->feasibility_time},
                         {"max_iterations", a->max_iterations}};
      row["wall_ms"] = 1e3 * o.wall_s;
      ++n.runs;
      n.max_wall_s = std::max(n.max_wall_s, o.wall_s);
      const std::string outcome = row["outcome"].get<std::string>();
      if (outcome == "crash") ++n.crashes;
      if (outcome == "hang") ++n.hangs;
      if (outcome == "rejected") ++n.rejected;
      if (outcome == "not_verified") {
        ++n.not_verified;
        binding[row.value("binding_term", std::string("(solver)"))]++;
      }
      if (outcome == "verified") {
        ++n.verified;
        const bool safe = row.value("independent_ok", false) && row.value("collision_free", true);
        if (!safe) {
          ++n.false_safe;
          row["false_safe_claim"] = true;
        }
        n.certified += row.value("certified", false);
        if (row.contains("fine_check_ok")) {
          ++n.fine_checked;
          if (!row["fine_check_ok"].get<bool>()) {
            ++n.false_certified;
            row["false_certified_claim"] = true;
          }
        }
      }
      if (o.wall_s > a->time_limit + a->grace) ++n.over_time;
      rows += row.dump() + "\n";
      if (!a->quiet && (outcome == "crash" || outcome == "hang" || row.contains("false_safe_claim") ||
                        row.contains("false_certified_claim")))
        std::cout << fmt::format("  {} {} seed {} {}: {}\n", outcome, c.family, c.seed,
                                 job_list[j].attitude_map, row.dump());
    }
    if (!a->jsonl.empty()) write_file_atomically(a->jsonl, rows);

    std::string reasons;
    for (const auto& [term, count] : binding)
      reasons += fmt::format("{}{} {}", reasons.empty() ? "" : ", ", count, term);
    std::cout << fmt::format(
        "runs {}: verified {} ({:.1f} %), not verified {}{}, rejected as input {}; problems "
        "without a corridor {}\n",
        n.runs, n.verified, n.runs ? 100.0 * n.verified / n.runs : 0.0, n.not_verified,
        reasons.empty() ? "" : " (binding: " + reasons + ")", n.rejected, n.no_corridor);
    // A run that finished, but after its deadline, is as bad as a hang for a caller that waits.
    std::cout << fmt::format(
        "crashes {}, hangs past the deadline {} (and {} finished after it), false 'verified' "
        "claims {}; longest run {:.2f} s\n",
        n.crashes, n.hangs, n.over_time, n.false_safe, n.max_wall_s);
    std::cout << fmt::format("certified {} of the {} verified{}\n", n.certified, n.verified,
                             a->fine_check > 0.0
                                 ? fmt::format("; checked again at {:g} s: {}, rejected {} (false "
                                               "'certified' claims)",
                                               a->fine_check, n.fine_checked, n.false_certified)
                                 : std::string());
    if (!a->jsonl.empty() && !a->quiet) std::cout << "  rows written to " << a->jsonl << "\n";
    return n.crashes == 0 && n.hangs == 0 && n.over_time == 0 && n.false_safe == 0 &&
                   n.false_certified == 0
               ? 0
               : 1;
  };
}

OMNITRAJ_SUBCOMMAND("bench", 20, add_bench_robustness_command);

}  // namespace omnitraj::cli
