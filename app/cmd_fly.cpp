// omnitraj fly WORLD [-o LOG.json] [--figures DIR]: a receding-horizon flight in simulation
// (fly/receding_horizon.hpp). The world is hidden from the planner; a simulated range sensor
// reveals it. Exit 0: reached the goal without touching the hidden world; 1: not; 2: bad input.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "app/body_options.hpp"
#include "app/commands.hpp"
#include "app/fly_options.hpp"
#include "app/front_end_options.hpp"
#include "app/output_path.hpp"
#include "app/python_tools.hpp"
#include "core/error.hpp"
#include "fly/flight_log.hpp"
#include "frontend/world_reader.hpp"
#include "io/json_file.hpp"

namespace omnitraj::cli {

namespace {

std::string figures_of(const std::string& log_path, const std::string& dir) {
  std::vector<std::string> tried;
  const std::string py = find_python(tried);
  const std::string script = find_tool_script("plot_flight.py", "OMNITRAJ_PLOT_FLIGHT_SCRIPT");
  if (py.empty()) {
    std::string list;
    for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
    return fmt::format("skipped: no Python with matplotlib and numpy (tried {}); install "
                       "python3-matplotlib (Debian)", list);
  }
  if (script.empty()) return "skipped: tools/plot_flight.py not found (set OMNITRAJ_PLOT_FLIGHT_SCRIPT)";
  const std::string cmd = shell_quoted(py) + " " + shell_quoted(script) + " " +
                          shell_quoted(log_path) + " --out " + shell_quoted(dir) + " --quiet";
  return std::system(cmd.c_str()) == 0 ? "flight_path.png, flight_latency.png in " + dir
                                        : "FAILED (see the Python error above): " + cmd;
}

}  // namespace

Run add_fly_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "fly", "Fly to a goal in simulation, replanning as a range sensor reveals a hidden world");
  struct Args {
    std::string world, output, figures;
    std::vector<double> start, goal;
    FlyArgs fly;
    BodyOptions body;
    CloudMapOptions load;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("world", a->world,
                  "the hidden world: omnitraj-map/1, a mesh, an OctoMap or a point cloud")
      ->required();
  cmd->add_option("-o,--output", a->output, "flight log to write (omnitraj-flight/1)");
  cmd->add_option("--figures", a->figures,
                  "folder for the figures (flown path over the revealed map, latency histogram); "
                  "needs -o");
  cmd->add_option("--start", a->start, "X Y Z (default: the map's suggested start)")->expected(3);
  cmd->add_option("--goal", a->goal, "X Y Z (default: the map's suggested goal)")->expected(3);
  add_fly_options(cmd, a->fly);
  add_body_options(cmd, a->body);
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing but errors and the outcome");

  return [a]() {
    const FlyOptions o = resolve_fly_options(a->fly);
    if (!a->output.empty()) check_output_path(a->output);
    if (!a->figures.empty() && a->output.empty())
      throw InputError("", "--figures", "needs -o/--output: the figures are drawn from the log");
    if (!a->figures.empty() && !std::filesystem::is_directory(a->figures))
      throw InputError("", "--figures", "'" + a->figures + "' is not a directory");
    const ObstacleMap world = load_world(a->world, a->load);
    if (a->start.empty() && !world.start)
      throw InputError(a->world, "--start", "is required (the map suggests no start)");
    if (a->goal.empty() && !world.goal)
      throw InputError(a->world, "--goal", "is required (the map suggests no goal)");
    const Vec3 start = a->start.empty() ? *world.start : Vec3(a->start[0], a->start[1], a->start[2]);
    const Vec3 goal = a->goal.empty() ? *world.goal : Vec3(a->goal[0], a->goal[1], a->goal[2]);
    if (!start.allFinite() || !goal.allFinite())
      throw InputError("", "--start/--goal", "must be finite");
    const Body body = resolve_body(a->body);
    FlyOptions run = o;
    apply_body(body, run.front);

    if (!a->quiet)
      std::cout << fmt::format(
          "omnitraj fly: {} ({} obstacles, hidden), {} from ({:.1f}, {:.1f}, {:.1f}) to ({:.1f}, "
          "{:.1f}, {:.1f})\n  sensor {:g} m, {:g} x {:g} deg, {} x {} rays; replan every {:g} s, "
          "budget {:g} s, {} start\n",
          a->world, world.obstacle_count(), body.describe(), start.x(), start.y(), start.z(),
          goal.x(), goal.y(), goal.z(), o.sensor.range, a->fly.horizontal_fov_deg,
          a->fly.vertical_fov_deg, o.sensor.horizontal_rays, o.sensor.vertical_rays,
          o.replan_period, o.budget, o.warm ? "warm" : "cold");
    const auto progress = [&](const ReplanRecord& r, const FlightLog&) {
      if (a->quiet) return;
      std::cout << fmt::format(
          "  t {:6.1f} s  {:6.2f} m to go  replan {:6.1f} ms (front end {:5.1f}, plan {:5.1f}), "
          "{:3d} it{}  {}{}\n",
          r.t, r.distance_to_goal, r.latency_ms, r.frontend_ms, r.plan_ms, r.iterations,
          r.cold_iterations >= 0 ? fmt::format(" (cold {})", r.cold_iterations) : "",
          r.switched ? (r.certified ? "verified, certified" : "verified") : "kept: ",
          r.switched ? (r.late ? ", LATE" : "") : r.failure);
      std::cout.flush();
    };
    const FlightLog log = fly(world, start, goal, body.vehicle, run, progress);
    const FlightStatistics s = flight_statistics(log);
    if (!a->output.empty())
      write_file_atomically(a->output,
                            flight_log_to_json(log, run, a->world, start, goal).dump(1) + "\n");
    std::cout << fmt::format(
        "  {}: {:.1f} s, {:.1f} m flown; hidden world: {}\n  {} replans ({} switched, {} "
        "certified, {} late), latency p50 {:.1f} ms, p99 {:.1f} ms, max {:.1f} ms\n",
        log.outcome, log.flight_time, log.path_length,
        log.collision_free ? fmt::format("no contact (least clearance {:.3f} m)",
                                         log.hidden_check.min_clearance)
                           : "COLLISION: " + log.hidden_check.describe(),
        s.replans, s.switched, s.certified, s.late, s.latency_p50_ms, s.latency_p99_ms,
        s.latency_max_ms);
    if (s.compared > 0)
      std::cout << fmt::format("  iterations: median warm {:g}, cold {:g} (warm / cold {:.2f})\n",
                               s.warm_median_iterations, s.cold_median_iterations,
                               s.warm_median_iterations / std::max(1.0, s.cold_median_iterations));
    if (!a->output.empty()) {
      std::cout << "  wrote " << a->output << "\n";
      if (!a->figures.empty()) std::cout << "  figures: " << figures_of(a->output, a->figures) << "\n";
    }
    return log.success() ? 0 : 1;
  };
}

OMNITRAJ_COMMAND(42, add_fly_command);

}  // namespace omnitraj::cli
