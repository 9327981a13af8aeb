// omnitraj bench paper: the paper's experiment. Random maps like the paper's (50 x 50 x 6 m,
// 300 cylinders, 30 rings), a trajectory from one corner to the diagonally opposite one on
// each, the time of every stage, and the obstacle check of the result against the map.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numeric>

#include <time.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/body_options.hpp"
#include "app/front_end_options.hpp"
#include "app/bench_timing.hpp"
#include "app/commands.hpp"
#include "problem/piece_pool.hpp"
#include "app/output_path.hpp"
#include "attitude/attitude_map.hpp"
#include "problem/constraint_problem.hpp"
#include "core/error.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"
#include "frontend/map_certificate.hpp"
#include "frontend/map_check.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/random_map.hpp"
#include "io/json_file.hpp"
#include "solvers/solver.hpp"

namespace omnitraj::cli {
namespace {


// CPU time of this thread: what the run costs, whatever else the machine is doing.
double thread_cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}


double mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

struct BenchArgs {
  int maps = 20;
  std::uint64_t seed = 1;
  std::string jsonl, solver, attitude_map;
  RandomMapOptions random;
  FrontendOptions front;
  FrontEndArgs front_end;
  BodyOptions body_files;
  Body body;
  bool quiet = false;
};

// One map: every stage timed, every failure a row with its status.
nlohmann::json run_one(const BenchArgs& a, std::uint64_t seed) {
  nlohmann::json row;
  row["seed"] = seed;
  RandomMapOptions ro = a.random;
  ro.seed = seed;
  const auto t0 = Clock::now();
  const ObstacleMap map = random_map(ro);
  const auto t1 = Clock::now();
  row["t_map_ms"] = ms(t0, t1);
  row["obstacles"] = map.obstacle_count();
  row["verified"] = false;
  row["pieces"] = 0;
  FrontendResult fr;
  try {
    fr = run_frontend(map, *map.start, *map.goal, a.front, a.body.vehicle);
  } catch (const PathNotFound& e) {
    row["status"] = "no_path";
    row["error"] = e.what();
    return row;
  } catch (const CorridorError& e) {
    row["status"] = "no_corridor";
    row["error"] = e.what();
    return row;
  }
  row["t_frontend_ms"] = fr.frontend_ms();
  row["t_grid_ms"] = fr.t_grid_ms;
  row["t_search_ms"] = fr.t_search_ms;
  row["t_corridor_ms"] = fr.t_corridor_ms;
  row["front_end"] = fr.front_end;
  if (fr.se3) row["t_se3_ms"] = fr.t_se3_ms, row["turns"] = fr.turns();
  row["path_length"] = fr.path_length();
  row["polytopes"] = fr.corridor.polytopes.size();
  row["cells_expanded"] = fr.grid_path.expanded;

  ProblemSpec spec = fr.problem;
  finish_problem(a.body, spec);
  spec.source = fmt::format("<bench paper seed {}>", seed);
  if (!a.solver.empty()) spec.settings.solver = a.solver;
  if (!a.attitude_map.empty()) spec.settings.attitude_map = a.attitude_map;
  const double c2 = thread_cpu_ms();
  const auto t2 = Clock::now();
  Planner planner(spec);
  const auto t3 = Clock::now();
  PlanResult result = planner.plan();
  const auto t4 = Clock::now();
  const double c4 = thread_cpu_ms();
  const int M = result.trajectory.pieces();
  // t_opt: setting up (corridor model, initial guess) and the solver's run, wall clock; the
  // dense check that plan() ends with is not optimisation. Its CPU time is measured again
  // on its own and taken off the CPU time of construction + plan().
  const double t_setup = ms(t2, t3), t_solve = result.summary.time_ms;
  const double t_opt = t_setup + t_solve;
  const double c5 = thread_cpu_ms();
  (void)check_trajectory(planner.model(), result.trajectory, planner.check_dt);
  const double t_opt_cpu = (c4 - c2) - (thread_cpu_ms() - c5);
  const auto t5 = Clock::now();
  const MapChecker checker(map, spec.vehicle.shape, MapCheckOptions{});
  const MapCheckReport report = checker.check(result.trajectory);
  const auto t6 = Clock::now();

  row["pieces"] = M;
  row["status"] = to_string(result.summary.status);
  row["solver"] = result.solver;
  row["attitude_map"] = result.attitude_map;
  row["iterations"] = result.summary.iterations;
  row["evaluations"] = result.summary.evaluations;
  row["t_setup_ms"] = t_setup;
  row["t_solve_ms"] = t_solve;
  row["t_opt_ms"] = t_opt;
  row["t_opt_per_piece_ms"] = t_opt / std::max(1, M);
  row["t_opt_cpu_ms"] = t_opt_cpu;
  row["t_opt_cpu_per_piece_ms"] = t_opt_cpu / std::max(1, M);
  row["t_map_check_ms"] = ms(t5, t6);
  row["t_total_ms"] = fr.frontend_ms() + fr.t_corridor_ms + t_opt;
  row["duration"] = result.trajectory.duration();
  row["cost"] = result.cost.total;  // at unit weights: the problem's own objective
  row["limits_ok"] = result.usable();
  row["collision_free"] = report.collision_free;
  row["min_clearance_m"] = report.min_clearance;
  row["nearest_obstacle"] = report.nearest;
  row["verified"] = result.usable() && report.collision_free;
  // Between samples too: the planner's certificate (corridor, limits), then the map's.
  bool certified = row["verified"].get<bool>() && result.certified();
  if (certified)
    certified = certify_against_map(checker, planner.model(), result.trajectory).certified;
  row["certified"] = certified;
  nlohmann::json mv = nlohmann::json::object();
  for (const TermReport& t : result.check.terms) mv[t.type] = t.max_violation;
  row["max_violation"] = mv;
  return row;
}

}  // namespace

Run add_bench_paper_command(CLI::App& bench) {
  auto* cmd = bench.add_subcommand(
      "paper", "The paper's experiment: random 50 x 50 x 6 m maps (300 cylinders, 30 rings), "
               "corner to opposite corner; times per stage, t_opt/M, obstacle check");
  auto a = std::make_shared<BenchArgs>();
  cmd->add_option("--maps", a->maps, "number of maps (seeds seed, seed+1, ...)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "first seed")->capture_default_str();
  cmd->add_option("--jsonl", a->jsonl, "write one JSON object per map to this file");
  cmd->add_option("--cylinders", a->random.cylinders, "cylinders per map")->capture_default_str();
  cmd->add_option("--rings", a->random.rings, "rings per map")->capture_default_str();
  cmd->add_option("--resolution", a->front.resolution, "grid cell edge, m")->capture_default_str();
  cmd->add_option("--clearance", a->front.clearance, "m the path keeps from obstacles")
      ->capture_default_str();
  cmd->add_option("--function-tolerance", a->front.settings.function_tolerance,
                  "settings.function_tolerance of the generated problems")
      ->capture_default_str();
  cmd->add_option("--threads", a->front.settings.threads,
                  "settings.threads of the generated problems (0 = one per core)")
      ->capture_default_str();
  cmd->add_option("--inner-waypoints", a->front.settings.inner_waypoints,
                  "settings.inner_waypoints of the generated problems: free or hull (the "
                  "paper's)")
      ->capture_default_str();
  cmd->add_option("--solver", a->solver, "solver backend (default: the problem's, lbfgs)");
  cmd->add_option("--attitude-map", a->attitude_map, "attitude map (default: stereographic)");
  add_body_options(cmd, a->body_files);
  add_front_end_options(cmd, a->front_end, a->front);
  cmd->add_flag("-q,--quiet", a->quiet, "print only the summary");
  return [a]() {
    resolve_front_end(a->front_end, a->front);
    if (a->maps < 1) throw InputError("", "--maps", "must be >= 1");
    a->body = resolve_body(a->body_files);
    if (a->body.templ) {
      // The template's settings, with this command's options on top (as they were parsed).
      const Settings given = a->front.settings;
      apply_body(a->body, a->front);
      a->front.settings.function_tolerance = given.function_tolerance;
      a->front.settings.threads = given.threads;
      a->front.settings.inner_waypoints = given.inner_waypoints;
    }
    if (!(a->front.resolution >= 0.05 && a->front.resolution <= 2.0))
      throw InputError("", "--resolution", "must be in [0.05, 2] m");
    if (!(a->front.clearance >= 0.0)) throw InputError("", "--clearance", "must be >= 0");
    if (a->random.cylinders < 0) throw InputError("", "--cylinders", "must be >= 0");
    if (a->random.rings < 0) throw InputError("", "--rings", "must be >= 0");
    if (!a->solver.empty() && !solvers().contains(a->solver))
      throw InputError("", "--solver", solvers().unknown(a->solver));
    if (!a->attitude_map.empty() && !attitude_maps().contains(a->attitude_map))
      throw InputError("", "--attitude-map", fmt::format("unknown attitude map '{}' (known: {})",
                                                         a->attitude_map, attitude_maps().known()));
    if (!(a->front.settings.function_tolerance >= 0.0))
      throw InputError("", "--function-tolerance", "must be >= 0");
    if (a->front.settings.threads < 0 || a->front.settings.threads > 1024)
      throw InputError("", "--threads", "must be in [0, 1024]");
    if (!is_inner_waypoints_mode(a->front.settings.inner_waypoints))
      throw InputError("", "--inner-waypoints",
                       fmt::format("must be free or hull (got '{}')",
                                   a->front.settings.inner_waypoints));
    if (!a->jsonl.empty()) check_output_path(a->jsonl, "--jsonl");
    std::string rows;  // written at the end, atomically (never a half file)
    std::cout << fmt::format(
        "omnitraj bench paper: {} maps of {:g} x {:g} x {:g} m, {} cylinders, {} rings, seeds "
        "{}..{}; {}\n",
        a->maps, a->random.size.x(), a->random.size.y(), a->random.size.z(), a->random.cylinders,
        a->random.rings, a->seed, a->seed + a->maps - 1,
        a->front.settings.threads == 1
            ? std::string("one thread")
            : fmt::format("{} threads for the terms", PiecePool::resolve(a->front.settings.threads)));
    std::vector<double> per_piece, cpu_per_piece, total, opt, pieces;
    int verified = 0, planned = 0;
    for (int i = 0; i < a->maps; ++i) {
      const std::uint64_t seed = a->seed + static_cast<std::uint64_t>(i);
      const nlohmann::json row = run_one(*a, seed);
      rows += row.dump() + "\n";
      const bool ok = row["verified"].get<bool>();
      verified += ok;
      if (row.contains("t_opt_ms")) {
        ++planned;
        per_piece.push_back(row["t_opt_per_piece_ms"].get<double>());
        cpu_per_piece.push_back(row["t_opt_cpu_per_piece_ms"].get<double>());
        opt.push_back(row["t_opt_ms"].get<double>());
        total.push_back(row["t_total_ms"].get<double>());
        pieces.push_back(row["pieces"].get<double>());
      }
      if (a->quiet) continue;
      if (row.contains("t_opt_ms"))
        std::cout << fmt::format(
            "  [{:>3}/{}] seed {:<5} M {:>3}  front {:6.1f} ms  corridor {:5.1f} ms  opt "
            "{:7.1f} ms ({:.3f} ms/piece, {} it)  {}  {}  clearance {:.3f} m\n",
            i + 1, a->maps, seed, row["pieces"].get<int>(), row["t_frontend_ms"].get<double>(),
            row["t_corridor_ms"].get<double>(), row["t_opt_ms"].get<double>(),
            row["t_opt_per_piece_ms"].get<double>(), row["iterations"].get<int>(),
            row["status"].get<std::string>(),
            ok ? "verified" : (row["collision_free"].get<bool>() ? "LIMITS EXCEEDED" : "COLLISION"),
            row["min_clearance_m"].get<double>());
      else
        std::cout << fmt::format("  [{:>3}/{}] seed {:<5} {}: {}\n", i + 1, a->maps, seed,
                                 row["status"].get<std::string>(), row["error"].get<std::string>());
    }
    const double rate = 100.0 * verified / a->maps;
    std::cout << fmt::format(
        "summary: {} of {} maps verified (collision-free against the map, limits kept): "
        "{:.1f} %; {} planned\n"
        "  t_opt/M  median {:.3f} ms, mean {:.3f} ms wall clock; CPU median {:.3f} ms, mean "
        "{:.3f} ms   (paper: 10.7 ms mean, i7-10750H, kappa = 16)\n"
        "  t_opt    median {:.1f} ms, mean {:.1f} ms   (paper: about 250 ms)\n"
        "  total (front end + corridor + optimisation)  median {:.1f} ms;  pieces M median {:g}\n",
        verified, a->maps, rate, planned, median(per_piece), mean(per_piece),
        median(cpu_per_piece), mean(cpu_per_piece), median(opt), mean(opt), median(total),
        median(pieces));
    const bool fast = mean(per_piece) <= 1.07;
    std::cout << fmt::format(
        "  target (mean t_opt/M at most 1.07 ms, 10x the paper's; >= 95 % verified): {}\n",
        fast && rate >= 95.0 ? "met" : "missed");
    if (!a->jsonl.empty()) {
      write_file_atomically(a->jsonl, rows);
      std::cout << "  rows written to " << a->jsonl << "\n";
    }
    return rate >= 95.0 ? 0 : 1;
  };
}

OMNITRAJ_SUBCOMMAND("bench", 10, add_bench_paper_command);


}  // namespace omnitraj::cli
