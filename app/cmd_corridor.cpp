// omnitraj corridor MAP -o PROBLEM.json: path search on the map and a safe flight corridor
// along the path, written as a complete omnitraj-problem/1 file that `omnitraj plan` takes.
#include <iostream>

#include <fmt/format.h>

#include "app/body_options.hpp"
#include "app/front_end_options.hpp"
#include "app/commands.hpp"
#include "app/output_path.hpp"
#include "core/error.hpp"
#include "problem/scenarios.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/world_reader.hpp"
#include "frontend/vector_text.hpp"
#include "io/problem_writer.hpp"

namespace omnitraj::cli {
namespace {


Vec3 vec3_option(const std::string& text, const char* option) {
  const auto v = parse_vector_text(text, 3);
  if (!v) throw InputError("", option, fmt::format("must be three numbers x,y,z (got '{}')", text));
  return *v;
}

}  // namespace

Run add_corridor_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "corridor", "Search a path on a map and write the corridor along it as a problem file");
  struct Args {
    std::string map, output, start, goal;
    FrontendOptions front;
    FrontEndArgs front_end;
    BodyOptions body;
    CloudMapOptions world;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("map", a->map,
                  "a world: omnitraj-map/1, a mesh (assimp), an OctoMap (.bt, .ot) or a point "
                  "cloud (.ply, .pcd, x y z text)")
      ->required();
  cmd->add_option("-o,--output", a->output, "problem file to write (omnitraj-problem/1)")
      ->required();
  cmd->add_option("--start", a->start, "x,y,z (default: the map's suggested start)");
  cmd->add_option("--goal", a->goal, "x,y,z (default: the map's suggested goal)");
  cmd->add_option("--resolution", a->front.resolution, "grid cell edge, m")->capture_default_str();
  cmd->add_option("--clearance", a->front.clearance,
                  "m the path keeps from obstacles and bounds")
      ->capture_default_str();
  cmd->add_option("--corridor-clearance", a->front.corridor.clearance,
                  "m the polytopes keep from obstacles")
      ->capture_default_str();
  cmd->add_option("--box-margin", a->front.corridor.box_margin,
                  "m a polytope may reach sideways from its path segment (1 m beyond its ends)")
      ->capture_default_str();
  auto* tolerance = cmd->add_option("--function-tolerance", a->front.settings.function_tolerance,
                                    "settings.function_tolerance written into the problem")
                        ->capture_default_str();
  auto* margin = cmd->add_option("--safety-margin", a->front.settings.safety_margin,
                                 "settings.safety_margin written into the problem: m the body "
                                 "keeps inside each polytope (down to what a passage leaves)")
                     ->capture_default_str();
  cmd->add_option("--joint-margin", a->front.corridor.joint_margin,
                  "m to spare around the body in every overlap and at start and goal (raised "
                  "to the safety margin + 0.02 m)")
      ->capture_default_str();
  cmd->add_option("--voxel", a->world.voxel, "voxel edge for point clouds, m")
      ->capture_default_str();
  cmd->add_option("--scale", a->world.scale, "meshes: multiply every coordinate by this")
      ->capture_default_str();
  cmd->add_option("--up-axis", a->world.up_axis, "meshes: the file's up axis (auto, x, y, z)")
      ->capture_default_str();
  add_front_end_options(cmd, a->front_end, a->front);
  add_body_options(cmd, a->body);
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing but errors");
  return [a, tolerance, margin]() {
    check_output_path(a->output);
    const Body body = resolve_body(a->body);
    {
      // A template's settings, with the options given here on top.
      const Settings given = a->front.settings;
      apply_body(body, a->front);
      if (tolerance->count()) a->front.settings.function_tolerance = given.function_tolerance;
      if (margin->count()) a->front.settings.safety_margin = given.safety_margin;
    }
    if (!(a->front.resolution >= 0.01 && a->front.resolution <= 5.0))
      throw InputError("", "--resolution", "must be in [0.01, 5] m");
    if (!(a->front.clearance >= 0.0)) throw InputError("", "--clearance", "must be >= 0");
    if (!(a->front.corridor.clearance > 0.0))
      throw InputError("", "--corridor-clearance", "must be > 0");
    if (!(a->front.corridor.box_margin > 0.0))
      throw InputError("", "--box-margin", "must be > 0");
    if (!(a->front.settings.function_tolerance >= 0.0))
      throw InputError("", "--function-tolerance", "must be >= 0");
    if (!(a->front.settings.safety_margin >= 0.0))
      throw InputError("", "--safety-margin", "must be >= 0");
    if (!(a->front.corridor.joint_margin >= 0.0))
      throw InputError("", "--joint-margin", "must be >= 0");
    if (!(a->world.voxel > 0.0)) throw InputError("", "--voxel", "must be > 0");
    resolve_front_end(a->front_end, a->front);
    const ObstacleMap map = load_world(a->map, a->world);
    if (a->start.empty() && !map.start)
      throw InputError(a->map, "--start", "is required (the map suggests no start)");
    if (a->goal.empty() && !map.goal)
      throw InputError(a->map, "--goal", "is required (the map suggests no goal)");
    const Vec3 start = a->start.empty() ? *map.start : vec3_option(a->start, "--start");
    const Vec3 goal = a->goal.empty() ? *map.goal : vec3_option(a->goal, "--goal");
    FrontendResult r;
    try {
      r = run_frontend(map, start, goal, a->front, body.vehicle);
    } catch (const PathNotFound& e) {
      std::cerr << "omnitraj corridor: no path: " << e.what() << "\n";
      return 1;
    } catch (const CorridorError& e) {
      std::cerr << "omnitraj corridor: no corridor: " << e.what() << "\n";
      return 1;
    }
    finish_problem(body, r.problem);
    r.problem.source = a->output;
    write_problem(a->output, r.problem);
    if (!a->quiet && r.front_end == "se3") {
      std::cout << fmt::format(
          "omnitraj corridor: {} ({} obstacles)\n{}"
          "  path      {:8.1f} ms  {}\n"
          "  corridor  {:8.1f} ms  {} polytopes around the swept body, every joint holds it "
          "at the path's pose ({})\n"
          "  wrote {}\n",
          a->map, map.obstacle_count(),
          r.grid_failure.empty() ? "" : fmt::format("  grid      no: {}\n", r.grid_failure),
          r.frontend_ms(), describe_front_end(r), r.t_corridor_ms, r.corridor.polytopes.size(),
          body.describe(), a->output);
    } else if (!a->quiet) {
      std::cout << fmt::format(
          "omnitraj corridor: {} ({} obstacles)\n"
          "  path      {:8.1f} ms  jump point search on {} x {} x {} cells of {:g} m, clearance {:g} "
          "m: {} jump points expanded, {:.1f} m, {} segments\n"
          "  corridor  {:8.1f} ms  {} polytopes, every overlap holds the body ({})\n"
          "  wrote {}\n",
          a->map, map.obstacle_count(), r.frontend_ms(), r.grid_dims[0], r.grid_dims[1],
          r.grid_dims[2], a->front.resolution, a->front.clearance, r.grid_path.expanded,
          polyline_length(r.path), r.path.size() - 1, r.t_corridor_ms,
          r.corridor.polytopes.size(), body.describe(), a->output);
    }
    return 0;
  };
}

OMNITRAJ_COMMAND(30, add_corridor_command);

}  // namespace omnitraj::cli
