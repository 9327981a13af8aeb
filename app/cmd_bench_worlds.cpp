// omnitraj bench worlds: the project's mesh worlds (frontend/mesh_worlds.hpp) from start to
// goal, each run in its own process: the world made and written as a mesh file, then read back
// (assimp), the grid, the path search, the corridor, the plan, and the obstacle check of the
// result against the mesh itself (FCL), every stage timed. Runs the pairs the generator labels
// passable by default. With --ompl-reference, OMPL's own RRT-Connect (bench/ompl_reference.hpp)
// runs on the same pair in the same process, its time to a simplified geometric path beside
// ours to a verified trajectory.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "app/body_options.hpp"
#include "app/front_end_options.hpp"
#include "app/bench_timing.hpp"
#include "app/commands.hpp"
#include "app/isolated_run.hpp"
#include "app/name_list.hpp"
#include "app/output_path.hpp"
#include "app/turn_option.hpp"
#include "core/build_config.hpp"
#include "core/error.hpp"
#include "frontend/map_certificate.hpp"
#include "frontend/map_check.hpp"
#include "frontend/mesh_worlds.hpp"
#include "frontend/mesh_writer.hpp"
#include "frontend/pipeline.hpp"
#include "io/json_file.hpp"
#include "io/mesh_reader.hpp"
#include "io/trajectory_writer.hpp"
#include "planner/planner.hpp"
#if OMNITRAJ_WITH_OMPL
#include "bench/ompl_reference.hpp"
#endif
#include "verify/independent_check.hpp"

namespace omnitraj::cli {
namespace {

using nlohmann::json;


struct WorldsArgs {
  std::string kinds = "rooms,shaft,warehouse,thin_walls", labels = "passable", jsonl;
  int seeds = 5, jobs = 1;
  std::uint64_t seed = 1;
  double timeout = 120.0;
  FrontendOptions front;
  FrontEndArgs front_end;
  bool ompl_reference = false;
  double ompl_budget = 30.0;
  std::string turn;  // --turn YAW,TILT
  double yaw = 0.0, tilt = 0.0;
  BodyOptions body_files;
  Body body;  // resolved in the parent, before the children are forked
  bool quiet = false;
};

struct RunSpec {
  std::string kind;
  std::uint64_t seed;
  int pair;
};

// The front end's stages on one pair: the mesh read back from the file the world was written
// to (assimp), the grid, the path search, the corridor.
struct FrontStages {
  double read_ms = 0.0;
  FrontendResult fr;
};

FrontStages front_end(const WorldsArgs& a, const MeshWorld& world, const WorldPair& pair,
                      const std::string& mesh_file) {
  FrontStages s;
  auto t = Clock::now();
  // The map as a user's file gives it: the world's bounds and the triangles read back; the
  // generator's description stays out of the timed read.
  ObstacleMap map;
  map.lo = world.map.lo;
  map.hi = world.map.hi;
  map.mesh = read_mesh_file(mesh_file);
  s.read_ms = ms(t, Clock::now());
  s.fr = run_frontend(map, pair.start, pair.goal, a.front, a.body.vehicle);
  return s;
}

// One start/goal pair of one world, in the child: the row as JSON text. The stages run twice
// in the same process: the first run's times are a fresh process's (page faults, cold
// caches), the second's ("_warm") what a planner that keeps running sees; the verdict is the
// first run's.
std::string run_pair(const WorldsArgs& a, const RunSpec& s) {
  json row = {{"kind", s.kind}, {"seed", s.seed}, {"pair", s.pair}, {"verified", false}};
  auto t = Clock::now();
  const MeshWorld world =
      turned_world(make_world(s.kind, s.seed, world_body_of(a.body.vehicle.shape)), a.yaw, a.tilt);
  const WorldPair& pair = world.pairs[static_cast<std::size_t>(s.pair)];
  row["label"] = passage_name(pair.label);
  row["triangles"] = world.map.mesh.faces.size();
  row["t_world_ms"] = ms(t, Clock::now());
  const std::string mesh_file = (std::filesystem::temp_directory_path() /
                                 fmt::format("omnitraj_bench_worlds_{}.stl", ::getpid()))
                                    .string();
  write_mesh_file(mesh_file, world.map.mesh);
  std::vector<FrontStages> runs;
  std::vector<double> opt_ms;
  PlanResult result;
  std::optional<Planner> first;  // the first run's planner: its model for the map certificate
  ProblemSpec spec;
  for (int run = 0; run < 2; ++run) {
    try {
      runs.push_back(front_end(a, world, pair, mesh_file));
    } catch (const PathNotFound& e) {
      row["status"] = "no_path";
      row["error"] = e.what();
      break;
    } catch (const CorridorError& e) {
      row["status"] = "no_corridor";
      row["error"] = e.what();
      break;
    }
    spec = runs.back().fr.problem;
    finish_problem(a.body, spec);
    spec.source = fmt::format("<bench worlds {} seed {} pair {}>", s.kind, s.seed, s.pair);
    t = Clock::now();
    Planner planner(spec);
    PlanResult r = planner.plan();
    opt_ms.push_back(ms(t, Clock::now()));
    if (run == 0) {
      result = std::move(r);
      // The independent dense check (verify/independent_check.hpp: no evaluation code shared
      // with the planner) of the trajectory file: corridor, limits, v = dp/dt, omega.
      const testing::IndependentReport ind =
          testing::independent_check(trajectory_to_json(result, planner.model(), 0.01), spec, 0.01);
      row["independent_ok"] = ind.ok();
      first.emplace(std::move(planner));
    }
  }
  std::error_code ec;
  std::filesystem::remove(mesh_file, ec);
  if (runs.size() < 2) return row.dump();
  for (int run = 0; run < 2; ++run) {
    const FrontStages& f = runs[static_cast<std::size_t>(run)];
    const std::string suffix = run == 0 ? "" : "_warm";
    row["t_read_ms" + suffix] = f.read_ms;
    row["t_grid_ms" + suffix] = f.fr.t_grid_ms;
    row["t_search_ms" + suffix] = f.fr.t_search_ms;
    row["t_corridor_ms" + suffix] = f.fr.t_corridor_ms;
    row["t_frontend_ms" + suffix] = f.read_ms + f.fr.frontend_ms() + f.fr.t_corridor_ms;
    row["t_opt_ms" + suffix] = opt_ms[static_cast<std::size_t>(run)];
    row["t_se3_ms" + suffix] = f.fr.t_se3_ms;
  }
  const FrontendResult& fr = runs[0].fr;
  row["front_end"] = fr.front_end;
  if (!fr.grid_failure.empty()) row["grid_failure"] = fr.grid_failure;
  row["polytopes"] = fr.corridor.polytopes.size();
  row["path_length"] = fr.path_length();
  row["turns"] = fr.turns();
  if (fr.se3) {
    row["se3_planner"] = fr.se3->planner;
    row["se3_guided"] = fr.se3->guided;
    row["se3_checks"] = fr.se3->checks;
    row["t_se3_guide_ms"] = fr.se3->t_guide_ms;
    row["t_se3_search_ms"] = fr.se3->t_search_ms;
    row["t_se3_simplify_ms"] = fr.se3->t_simplify_ms;
    row["se3_rotation_deg"] = fr.se3->rotation * 180.0 / M_PI;
  }
  t = Clock::now();
  const MapChecker checker(world.map, spec.vehicle.shape, MapCheckOptions{});
  const MapCheckReport report = checker.check(result.trajectory);
  row["t_map_check_ms"] = ms(t, Clock::now());
  row["status"] = to_string(result.summary.status);
  row["pieces"] = result.trajectory.pieces();
  row["iterations"] = result.summary.iterations;
  row["duration"] = result.trajectory.duration();
  row["limits_ok"] = result.usable();
  row["collision_free"] = report.collision_free;
  row["min_clearance_m"] = report.min_clearance;
  row["nearest_obstacle"] = report.nearest;
  row["verified"] = result.usable() && report.collision_free;
  // Between samples too: the planner's certificate (corridor, limits), then the map's.
  row["certified"] = row["verified"].get<bool>() && result.certified() &&
                     certify_against_map(checker, first->model(), result.trajectory).certified;
  // A claim checked again ten times as densely (0.001 s): a verified run this check or the
  // independent check rejects is a false claim.
  MapCheckOptions fine;
  fine.dt = 0.001;
  const MapCheckReport dense = MapChecker(world.map, spec.vehicle.shape, fine).check(result.trajectory);
  row["dense_collision_free"] = dense.collision_free;
  row["false_claim"] =
      row["verified"].get<bool>() && (!dense.collision_free || !row["independent_ok"].get<bool>());
#if OMNITRAJ_WITH_OMPL
  if (a.ompl_reference) {
    const bench::OmplReference ref = bench::ompl_rrt_connect_reference(
        world.map, spec.vehicle.shape, pair.start, spec.start.attitude, pair.goal,
        spec.goal.attitude, a.ompl_budget);
    row["ompl_solved"] = ref.solved;
    row["t_ompl_solve_ms"] = ref.t_solve_ms;
    row["t_ompl_simplify_ms"] = ref.t_simplify_ms;
    row["t_ompl_ms"] = ref.total_ms();
    row["ompl_length"] = ref.length;
  }
#endif
  return row.dump();
}

}  // namespace

Run add_bench_worlds_command(CLI::App& bench) {
  auto* cmd = bench.add_subcommand(
      "worlds", "The project's mesh worlds (rooms, shaft, warehouse, thin walls) from start to "
                "goal: grid, path, corridor, plan and the FCL check against the mesh, timed");
  auto a = std::make_shared<WorldsArgs>();
  cmd->add_option("--kinds", a->kinds, "comma-separated world kinds")->capture_default_str();
  cmd->add_option("--seeds", a->seeds, "worlds per kind (seeds seed, seed+1, ...)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "first seed")->capture_default_str();
  cmd->add_option("--labels", a->labels,
                  "which pairs to run, comma-separated: passable, needs_turn, blocked")
      ->capture_default_str();
  cmd->add_option("--resolution", a->front.resolution, "grid cell edge, m")->capture_default_str();
  cmd->add_option("--clearance", a->front.clearance, "m the path keeps from obstacles")
      ->capture_default_str();
  add_front_end_options(cmd, a->front_end, a->front);
  cmd->add_flag("--ompl-reference", a->ompl_reference,
                "also time OMPL's own RRT-Connect to a simplified geometric path on each pair "
                "(OMPL.app's setup: no margin, uniform samples), in the same process");
  cmd->add_option("--ompl-budget", a->ompl_budget, "s the reference RRT-Connect may take")
      ->capture_default_str();
  cmd->add_option("--turn", a->turn,
                  "YAW,TILT: every world turned as a whole (`omnitraj world --turn`): walls, "
                  "doors and windows at angles to the axes");
  cmd->add_option("--jobs", a->jobs, "runs at once (each in its own process)")
      ->capture_default_str();
  cmd->add_option("--timeout", a->timeout, "s after which a run is killed and counted as hung")
      ->capture_default_str();
  cmd->add_option("--jsonl", a->jsonl, "write one JSON object per run to this file");
  add_body_options(cmd, a->body_files);
  cmd->add_flag("-q,--quiet", a->quiet, "print only the summary");
  return [a]() {
    a->body = resolve_body(a->body_files);
    apply_body(a->body, a->front);
    resolve_front_end(a->front_end, a->front);
    if (a->ompl_reference && !build::kOmpl.built_in)
      throw InputError("", "--ompl-reference", build::kOmpl.what_it_takes);
    if (!(a->ompl_budget > 0.0)) throw InputError("", "--ompl-budget", "must be > 0");
    std::tie(a->yaw, a->tilt) = turn_option(a->turn);
    const std::vector<std::string> kinds = split(a->kinds, ',');
    for (const std::string& k : kinds)
      if (std::find(world_kinds().begin(), world_kinds().end(), k) == world_kinds().end())
        throw InputError("", "--kinds", fmt::format("unknown world kind '{}' (known: {})", k,
                                                    fmt::join(world_kinds(), ", ")));
    const std::vector<std::string> labels = split(a->labels, ',');
    for (const std::string& l : labels)
      if (l != "passable" && l != "needs_turn" && l != "blocked")
        throw InputError("", "--labels", fmt::format("unknown label '{}' (known: passable, "
                                                     "needs_turn, blocked)", l));
    if (a->seeds < 1) throw InputError("", "--seeds", "must be >= 1");
    if (a->jobs < 1 || a->jobs > 64) throw InputError("", "--jobs", "must be in [1, 64]");
    if (!(a->timeout > 0.0)) throw InputError("", "--timeout", "must be > 0");
    if (!(a->front.resolution >= 0.02 && a->front.resolution <= 2.0))
      throw InputError("", "--resolution", "must be in [0.02, 2] m");
    if (!(a->front.clearance >= 0.0)) throw InputError("", "--clearance", "must be >= 0");
    if (!a->jsonl.empty()) check_output_path(a->jsonl, "--jsonl");

    // The pairs are listed here (the generator is deterministic and fast); each is one job.
    std::vector<RunSpec> runs;
    for (const std::string& k : kinds)
      for (int i = 0; i < a->seeds; ++i) {
        const std::uint64_t seed = a->seed + static_cast<std::uint64_t>(i);
        const MeshWorld w = make_world(k, seed, world_body_of(a->body.vehicle.shape));
        for (std::size_t p = 0; p < w.pairs.size(); ++p)
          if (std::find(labels.begin(), labels.end(), passage_name(w.pairs[p].label)) != labels.end())
            runs.push_back({k, seed, static_cast<int>(p)});
      }
    std::vector<std::function<std::string()>> jobs;
    for (const RunSpec& r : runs) jobs.push_back([a, r]() { return run_pair(*a, r); });
    std::cout << fmt::format("omnitraj bench worlds: {} runs ({} pairs; kinds {}; seeds {}..{}), "
                             "{} at once; {}; front end {}{}\n",
                             runs.size(), a->labels, a->kinds, a->seed, a->seed + a->seeds - 1,
                             a->jobs, a->body.describe(), a->front_end.front_end,
                             a->turn.empty() ? "" : fmt::format("; worlds turned by yaw {} and "
                                                                "tilt {} degrees", a->yaw, a->tilt));
    std::vector<json> rows(runs.size());
    const auto outcomes = run_isolated(jobs, a->jobs, a->timeout, [&](int i, const IsolatedOutcome& o) {
      json row;
      if (o.kind == IsolatedOutcome::Kind::finished) {
        try {
          row = json::parse(o.output);
        } catch (const json::exception&) {
          row = {{"status", "crash"}, {"error", "unreadable result"}};
        }
      } else {
        row = {{"status", o.kind == IsolatedOutcome::Kind::hung ? "hang" : "crash"},
               {"error", o.describe()}};
      }
      const RunSpec& r = runs[static_cast<std::size_t>(i)];
      row["kind"] = r.kind, row["seed"] = r.seed, row["pair"] = r.pair;
      if (!row.contains("verified")) row["verified"] = false;
      row["wall_ms"] = 1e3 * o.wall_s;
      rows[static_cast<std::size_t>(i)] = row;
      if (a->quiet) return;
      const bool planned = row.contains("t_opt_ms");
      std::cout << fmt::format(
          "  {:<10} seed {:<3} pair {:<2} {:<10} {}\n", r.kind, r.seed, r.pair,
          row.value("label", ""),
          planned ? fmt::format("{:<4} front {:7.1f} ms  opt {:7.1f} ms  check {:6.1f} ms  {}  {}{}",
                                row.value("front_end", std::string()),
                                row["t_frontend_ms"].get<double>(), row["t_opt_ms"].get<double>(),
                                row["t_map_check_ms"].get<double>(),
                                row["status"].get<std::string>(),
                                row["verified"].get<bool>() ? "verified"
                                : row["collision_free"].get<bool>() ? "LIMITS EXCEEDED"
                                                                    : "COLLISION",
                                row.contains("t_ompl_ms")
                                    ? fmt::format("  (OMPL RRT-Connect {:.1f} ms{})",
                                                  row["t_ompl_ms"].get<double>(),
                                                  row["ompl_solved"].get<bool>() ? "" : ", no path")
                                    : std::string())
                  : fmt::format("{}: {}", row["status"].get<std::string>(),
                                row.value("error", std::string())));
    });
    (void)outcomes;
    // Per kind and overall: verified share, false claims (none can be: verified is the FCL
    // check's verdict), and the stages' medians.
    std::map<std::string, std::pair<int, int>> per_kind;
    std::vector<double> front, opt, check, front_warm, opt_warm;
    int verified = 0, statuses_failed = 0, false_claims = 0;
    std::map<std::string, int> failures, used;
    // To a verified trajectory (front end + optimisation) beside OMPL's reference, per run.
    std::vector<double> ours, ours_warm, ompl;
    int ompl_solved = 0, ours_faster = 0, paired = 0;
    std::string text;
    for (const json& row : rows) {
      text += row.dump() + "\n";
      auto& k = per_kind[row["kind"].get<std::string>()];
      ++k.second;
      const bool ok = row["verified"].get<bool>();
      k.first += ok, verified += ok;
      false_claims += row.value("false_claim", false);
      if (!ok) ++failures[row.value("status", std::string("?"))], ++statuses_failed;
      if (row.contains("t_opt_ms")) {
        front.push_back(row["t_frontend_ms"].get<double>());
        opt.push_back(row["t_opt_ms"].get<double>());
        check.push_back(row["t_map_check_ms"].get<double>());
        front_warm.push_back(row["t_frontend_ms_warm"].get<double>());
        opt_warm.push_back(row["t_opt_ms_warm"].get<double>());
        ++used[row.value("front_end", std::string("?"))];
      }
      if (row.contains("t_ompl_ms")) {
        ompl.push_back(row["t_ompl_ms"].get<double>());
        ompl_solved += row["ompl_solved"].get<bool>();
      }
      if (ok) {
        ours.push_back(row["t_frontend_ms"].get<double>() + row["t_opt_ms"].get<double>());
        ours_warm.push_back(row["t_frontend_ms_warm"].get<double>() +
                            row["t_opt_ms_warm"].get<double>());
        if (row.contains("t_ompl_ms")) {
          ++paired;
          ours_faster += ours_warm.back() < row["t_ompl_ms"].get<double>();
        }
      }
    }
    std::string kinds_text, failure_text;
    for (const auto& [k, c] : per_kind) kinds_text += fmt::format("  {} {}/{}", k, c.first, c.second);
    for (const auto& [s, c] : failures) failure_text += fmt::format(" {} {}", c, s);
    const int n = static_cast<int>(rows.size());
    std::cout << fmt::format(
        "summary: {} of {} runs verified ({:.1f} %): {}\n"
        "  false claims (verified, but the check at 0.001 s finds a collision or the independent "
        "check fails): {}\n"
        "  not verified:{}\n"
        "  medians: front end (read + grid + search + corridor) {:.1f} ms, optimisation {:.1f} "
        "ms, FCL check {:.1f} ms (a fresh process)\n"
        "           front end {:.1f} ms, optimisation {:.1f} ms (the same again in that "
        "process)\n",
        verified, n, n ? 100.0 * verified / n : 0.0, kinds_text, false_claims,
        failure_text.empty() ? " none" : failure_text, median(front), median(opt),
        median(check), median(front_warm), median(opt_warm));
    std::string used_text;
    for (const auto& [f, c] : used) used_text += fmt::format(" {} {}", f, c);
    std::cout << fmt::format("  front end that served (of the runs that reached the optimiser):{}\n",
                             used_text.empty() ? " none" : used_text);
    if (!ompl.empty())
      std::cout << fmt::format(
          "  to a verified trajectory (front end + optimisation, verified runs): median {:.1f} "
          "ms fresh, {:.1f} ms warm\n"
          "  OMPL RRT-Connect to a simplified geometric path (same pairs, same processes): "
          "median {:.1f} ms, {} of {} solved\n"
          "  ratio of medians (warm / OMPL): {:.2f}; runs where the verified trajectory came "
          "first: {} of {}\n",
          median(ours), median(ours_warm), median(ompl), ompl_solved, ompl.size(),
          median(ours_warm) / median(ompl), ours_faster, paired);
    if (!a->jsonl.empty()) {
      write_file_atomically(a->jsonl, text);
      std::cout << "  rows written to " << a->jsonl << "\n";
    }
    return n > 0 && verified * 100 >= 95 * n && false_claims == 0 ? 0 : 1;
  };
}

OMNITRAJ_SUBCOMMAND("bench", 15, add_bench_worlds_command);

}  // namespace omnitraj::cli
