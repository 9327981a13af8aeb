// omnitraj bench fly [--maps N] [--seed S]: receding-horizon flights (`omnitraj fly`) on N
// seeded random maps of the paper's density that the body can cross (the front end finds a
// corridor on the whole map; the others are named and left out), warm-started and compared
// with cold replans at every replan: the share that reaches the goal without touching the hidden world, the replan
// latency p50 / p99, and the median iterations warm and cold (docs/performance.md).
#include <iostream>

#include <fmt/format.h>

#include "app/body_options.hpp"
#include "app/commands.hpp"
#include "app/fly_options.hpp"
#include "app/output_path.hpp"
#include "core/error.hpp"
#include "fly/flight_log.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/random_map.hpp"
#include "io/json_file.hpp"

namespace omnitraj::cli {

Run add_bench_fly_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "fly", "Receding-horizon flights on seeded random maps: success, latency, warm vs cold");
  struct Args {
    int maps = 50;
    std::uint64_t seed = 1;
    double size = 25.0;
    std::string jsonl;
    FlyArgs fly;
    BodyOptions body;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  a->fly.options.compare_cold = true;
  cmd->add_option("--maps", a->maps,
                  "flights, on the seeds from --seed on (a map the body cannot cross even when "
                  "it is all known is left out and named)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "the first map's seed")->capture_default_str();
  cmd->add_option("--size", a->size,
                  "m: the maps are size x size x 6 m, with the paper's density of cylinders "
                  "(300 per 2500 m^2) and rings (30 per 2500 m^2)")
      ->capture_default_str();
  cmd->add_option("--jsonl", a->jsonl, "one JSON line per flight (its statistics)");
  add_fly_options(cmd, a->fly);
  add_body_options(cmd, a->body);
  cmd->add_flag("-q,--quiet", a->quiet, "no line per flight");

  return [a]() {
    if (a->maps < 1 || a->maps > 10000) throw InputError("", "--maps", "must be in [1, 10000]");
    if (!(a->size >= 10.0 && a->size <= 200.0)) throw InputError("", "--size", "must be in [10, 200] m");
    if (!a->jsonl.empty()) check_output_path(a->jsonl, "--jsonl");
    FlyOptions o = resolve_fly_options(a->fly);
    const Body body = resolve_body(a->body);
    apply_body(body, o.front);
    std::cout << fmt::format(
        "omnitraj bench fly: {} maps of {:g} x {:g} x 6 m, sensor {:g} m, replan every {:g} s "
        "(budget {:g} s), {}{}\n",
        a->maps, a->size, a->size, o.sensor.range, o.replan_period, o.budget,
        o.warm ? "warm" : "cold", o.compare_cold ? ", cold compared at every replan" : "");
    int reached = 0, collisions = 0, success = 0;
    std::vector<double> latency, warm, cold, ratio;
    std::string rows;
    std::vector<std::string> failures;
    // A map the body cannot cross even when it is all known (the front end on the whole
    // map finds no path or no corridor) is no test of the flight: it is left out and named,
    // and the next seed taken, until `maps` flights are flown.
    std::vector<std::uint64_t> impassable;
    int flown = 0;
    for (int m = 0; flown < a->maps && m < 4 * a->maps; ++m) {
      RandomMapOptions ro;
      ro.seed = a->seed + static_cast<std::uint64_t>(m);
      ro.size = Vec3(a->size, a->size, 6.0);
      const double area = a->size * a->size / 2500.0;
      ro.cylinders = static_cast<int>(std::lround(300 * area));
      ro.rings = static_cast<int>(std::lround(30 * area));
      const ObstacleMap world = random_map(ro);
      try {
        (void)run_frontend(world, *world.start, *world.goal, o.front, body.vehicle);
      } catch (const std::exception&) {
        impassable.push_back(ro.seed);
        continue;
      }
      ++flown;
      FlyOptions run = o;
      run.sensor.seed = o.sensor.seed + static_cast<std::uint64_t>(m);
      const FlightLog log = fly(world, *world.start, *world.goal, body.vehicle, run);
      const FlightStatistics s = flight_statistics(log);
      reached += log.reached;
      collisions += !log.collision_free;
      success += log.success();
      for (std::size_t k = 0; k < log.replans.size(); ++k) {
        const ReplanRecord& r = log.replans[k];
        if (k > 0) latency.push_back(r.latency_ms);  // the first plan is made at rest
        if (r.cold_iterations >= 0) {
          warm.push_back(r.iterations);
          cold.push_back(r.cold_iterations);
          if (r.cold_iterations > 0) ratio.push_back(double(r.iterations) / r.cold_iterations);
        }
      }
      if (!log.success())
        failures.push_back(fmt::format("seed {}: {}{}", ro.seed, log.outcome,
                                       log.collision_free ? "" : "; COLLISION: " + log.hidden_check.describe()));
      nlohmann::json row = {{"seed", ro.seed},
                            {"reached", log.reached},
                            {"collision_free", log.collision_free},
                            {"outcome", log.outcome},
                            {"flight_time", log.flight_time},
                            {"path_length", log.path_length},
                            {"replans", s.replans},
                            {"switched", s.switched},
                            {"late", s.late},
                            {"latency_p50_ms", s.latency_p50_ms},
                            {"latency_p99_ms", s.latency_p99_ms},
                            {"warm_median_iterations", s.warm_median_iterations},
                            {"cold_median_iterations", s.cold_median_iterations}};
      rows += row.dump() + "\n";
      if (!a->quiet)
        std::cout << fmt::format(
            "  seed {:3}: {:>8}  {:5.1f} s  {:3} replans  latency p50 {:5.1f} ms p99 {:6.1f} ms"
            "  iterations warm {:g} cold {:g}  {}\n",
            ro.seed, log.success() ? "ok" : "FAILED", log.flight_time, s.replans,
            s.latency_p50_ms, s.latency_p99_ms, s.warm_median_iterations,
            s.cold_median_iterations, log.outcome);
    }
    if (!a->jsonl.empty()) write_file_atomically(a->jsonl, rows);
    std::cout << fmt::format(
        "reached the goal without contact: {} of {} ({:.1f} %); reached {}, in contact with the "
        "hidden world {}\n",
        success, flown, 100.0 * success / std::max(1, flown), reached, collisions);
    if (!impassable.empty()) {
      std::string list;
      for (std::uint64_t seed : impassable) list += (list.empty() ? "" : ", ") + std::to_string(seed);
      std::cout << fmt::format(
          "left out: {} maps the body cannot cross even with the whole map known (seeds {})\n",
          impassable.size(), list);
    }
    std::cout << fmt::format(
        "replan latency (front end + plan, {} replans after the first of each flight): p50 "
        "{:.1f} ms, p99 {:.1f} ms\n",
        latency.size(), quantile(latency, 0.5), quantile(latency, 0.99));
    if (!warm.empty())
      std::cout << fmt::format(
          "iterations over {} replans: median warm {:g}, cold {:g}, ratio of the medians {:.2f}; "
          "median of the per-replan ratios {:.2f}\n",
          warm.size(), quantile(warm, 0.5), quantile(cold, 0.5),
          quantile(warm, 0.5) / std::max(1.0, quantile(cold, 0.5)), quantile(ratio, 0.5));
    for (const std::string& f : failures) std::cout << "  " << f << "\n";
    return 0;
  };
}

OMNITRAJ_SUBCOMMAND("bench", 40, add_bench_fly_command);

}  // namespace omnitraj::cli
