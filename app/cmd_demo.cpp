// omnitraj demo [--out DIR]: the whole pipeline on the paper's random map (seed fixed): map,
// path search, corridor, planning, the obstacle check against the map, the figures and the
// swept body. With --scenario NAME it plans one of the built-in corridor problems instead.
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>


#include <fmt/format.h>

#include "app/body_options.hpp"
#include "app/front_end_options.hpp"
#include "app/commands.hpp"
#include "io/mesh_reader.hpp"
#include "app/python_tools.hpp"
#include "app/summary.hpp"
#include "problem/constraint_problem.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"
#include "frontend/map_certificate.hpp"
#include "frontend/map_check.hpp"
#include "frontend/mesh_export.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/random_map.hpp"
#include "io/json_file.hpp"
#include "io/problem_writer.hpp"
#include "io/trajectory_writer.hpp"

namespace omnitraj::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;


struct DemoArgs {
  std::string out = "omnitraj-demo", scenario;
  std::uint64_t seed = 1;
  bool figures = true;
  BodyOptions body_files;
  Body body;
  FrontendOptions front;  // the front end's choice and the SE(3) search's options
  FrontEndArgs front_end;
};

// Stage 6: figures (Python, when available) and the swept body (always).
void make_figures(const DemoArgs& a, const fs::path& dir, const Trajectory& traj,
                  const Vehicle& vehicle, bool with_map, int stage, int stages) {
  auto t0 = Clock::now();
  const fs::path mesh = dir / "swept_body.obj";
  // The vehicle's own mesh when its shape came from one (and the file stays small: at most
  // about two million faces in all), else the hull of its shape.
  SweptMeshInfo info;
  std::optional<TriangleMesh> body_mesh;
  if (vehicle.shape_mesh) {
    MeshReadOptions o;
    o.scale = vehicle.shape_mesh->scale, o.up_axis = vehicle.shape_mesh->up_axis;
    body_mesh = read_mesh_file(vehicle.shape_mesh->file, o);
    if (body_mesh->faces.size() * (traj.duration() / 0.1 + 2) > 2e6) body_mesh.reset();
  }
  info = body_mesh ? write_swept_body_obj(mesh.string(), traj, *body_mesh, 0.1)
                   : write_swept_body_obj(mesh.string(), traj, vehicle.shape, 0.1);
  std::string figures = "skipped (--no-figures)";
  bool ok = true;
  if (a.figures) {
    std::vector<std::string> tried;
    const std::string py = find_python(tried);
    const std::string script = find_tool_script("plot_trajectory.py", "OMNITRAJ_PLOT_SCRIPT");
    if (py.empty()) {
      std::string list;
      for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
      figures = fmt::format(
          "skipped: no Python with matplotlib and numpy (tried {}); install it with "
          "'sudo apt-get install python3-matplotlib' (Debian) and run this again",
          list);
    } else if (script.empty()) {
      figures = "skipped: tools/plot_trajectory.py not found (set OMNITRAJ_PLOT_SCRIPT)";
    } else {
      std::string cmd = shell_quoted(py) + " " + shell_quoted(script) + " --problem " +
                        shell_quoted((dir / "problem.json").string()) + " --trajectory " +
                        shell_quoted((dir / "trajectory.json").string()) + " --out " +
                        shell_quoted(dir.string()) + " --quiet";
      if (with_map) cmd += " --map " + shell_quoted((dir / "map.json").string());
      ok = std::system(cmd.c_str()) == 0;
      figures = ok ? "dynamics.png, top_view.png, view_3d.png, attitude.png (" + py + ")"
                   : "FAILED (see the Python error above): " + cmd;
    }
  }
  std::cout << fmt::format("  [{}/{}] figures  {:8.1f} ms  {}\n", stage, stages, ms_since(t0),
                           figures);
  std::cout << fmt::format("                           swept body: {} poses of the body, {} faces -> {}\n",
                           info.instances, info.faces, mesh.string());
}

// The built-in problem named by --scenario; an unknown name is bad input.
ProblemSpec scenario_named(const std::string& name) {
  try {
    return scenario(name);
  } catch (const std::invalid_argument& e) {
    throw InputError("", "--scenario", e.what());
  }
}

int run_scenario(const DemoArgs& a, ProblemSpec spec) {
  const fs::path dir(a.out);
  std::cout << fmt::format("omnitraj demo: built-in '{}' problem -> {}\n", a.scenario, a.out);
  write_problem((dir / "problem.json").string(), spec);
  auto t0 = Clock::now();
  Planner planner(spec);
  PlanResult result = planner.plan(progress_printer(true));
  write_trajectory((dir / "trajectory.json").string(), result, planner.model(), 0.01);
  std::cout << fmt::format("  [1/2] plan     {:8.1f} ms  {} pieces -> {}\n", ms_since(t0),
                           result.trajectory.pieces(), (dir / "trajectory.json").string());
  print_summary(std::cout, result, planner.model(), planner.check_dt);
  make_figures(a, dir, result.trajectory, spec.vehicle, false, 2, 2);
  std::cout << "  files in " << a.out << "\n";
  return result.usable() ? 0 : 1;
}

int run_pipeline(const DemoArgs& a) {
  const fs::path dir(a.out);
  const int N = 6;
  std::cout << fmt::format(
      "omnitraj demo: the paper's random map (50 x 50 x 6 m, 300 cylinders, 30 rings, seed {}), "
      "corner to corner -> {}\n",
      a.seed, a.out);

  auto t0 = Clock::now();
  const ObstacleMap map = paper_map(a.seed);
  write_map_file((dir / "map.json").string(), map);
  std::cout << fmt::format("  [1/{}] map      {:8.1f} ms  {} obstacles -> {}\n", N, ms_since(t0),
                           map.obstacle_count(), (dir / "map.json").string());

  FrontendOptions options = a.front;
  apply_body(a.body, options);
  FrontendResult fr;
  try {
    fr = run_frontend(map, *map.start, *map.goal, options, a.body.vehicle);
  } catch (const PathNotFound& e) {
    std::cerr << "omnitraj demo: no path: " << e.what() << "\n";
    return 1;
  } catch (const CorridorError& e) {
    std::cerr << "omnitraj demo: no corridor: " << e.what() << "\n";
    return 1;
  }
  nlohmann::json path = {{"format", "omnitraj-path/1"}, {"clearance", options.clearance},
                         {"resolution", options.resolution}, {"front_end", fr.front_end}};
  for (const char* key : {"grid_path", "path"}) {
    nlohmann::json pts = nlohmann::json::array();
    for (const Vec3& p : key == std::string("path") ? fr.path : fr.grid_path.points)
      pts.push_back({p.x(), p.y(), p.z()});
    path[key] = pts;
  }
  if (fr.se3) {  // the SE(3) path's attitudes, one per point of "path"
    nlohmann::json qs = nlohmann::json::array();
    for (const Vec4& q : fr.se3->attitudes) qs.push_back({q[0], q[1], q[2], q[3]});
    path["attitudes"] = qs;
  }
  write_file_atomically((dir / "path.json").string(), path.dump() + "\n");
  if (fr.front_end == "se3")
    std::cout << fmt::format("  [2/{}] path     {:8.1f} ms  {}{} -> {}\n", N, fr.frontend_ms(),
                             describe_front_end(fr),
                             fr.grid_failure.empty() ? "" : " (the grid found none)",
                             (dir / "path.json").string());
  else
    std::cout << fmt::format(
        "  [2/{}] path     {:8.1f} ms  jump point search on {} x {} x {} cells of {:g} m (clearance "
        "{:g} m): {} jump points expanded, {:.1f} m in {} segments -> {}\n",
        N, fr.frontend_ms(), fr.grid_dims[0], fr.grid_dims[1], fr.grid_dims[2], options.resolution,
        options.clearance, fr.grid_path.expanded, polyline_length(fr.path), fr.path.size() - 1,
        (dir / "path.json").string());

  ProblemSpec spec = fr.problem;
  finish_problem(a.body, spec);
  spec.source = (dir / "problem.json").string();
  write_problem(spec.source, spec);
  std::cout << fmt::format(
      "  [3/{}] corridor {:8.1f} ms  {} polytopes, every overlap holds {} -> {}\n", N,
      fr.t_corridor_ms, fr.corridor.polytopes.size(), a.body.describe(), spec.source);

  t0 = Clock::now();
  Planner planner(spec);
  PlanResult result = planner.plan(progress_printer(true));
  const double t_plan = ms_since(t0);
  write_trajectory((dir / "trajectory.json").string(), result, planner.model(), 0.01);
  std::cout << fmt::format("  [4/{}] plan     {:8.1f} ms  {} pieces, {:.3f} ms per piece -> {}\n",
                           N, t_plan, result.trajectory.pieces(),
                           result.summary.time_ms / std::max(1, result.trajectory.pieces()),
                           (dir / "trajectory.json").string());
  print_summary(std::cout, result, planner.model(), planner.check_dt);

  t0 = Clock::now();
  const MapChecker checker(map, spec.vehicle.shape, MapCheckOptions{});
  const MapCheckReport report = checker.check(result.trajectory);
  std::cout << fmt::format("  [5/{}] check    {:8.1f} ms  against the map's {} obstacles and "
                           "bounds: {}\n",
                           N, ms_since(t0), map.obstacle_count(), report.describe());
  // The map between samples too, where the planner certified the corridor and the limits.
  bool certified = result.certified() && report.collision_free;
  if (certified) {
    t0 = Clock::now();
    const Certificate mc = certify_against_map(checker, planner.model(), result.trajectory);
    certified = mc.certified;
    std::cout << fmt::format(
        "           {:8.1f} ms  {}\n", ms_since(t0),
        mc.certified ? fmt::format("certified clear of the map between samples too (least "
                                   "clearance {:.3f} m)", mc.claims[0].min_clearance)
                     : "NOT certified against the map: " + mc.reason);
  }

  make_figures(a, dir, result.trajectory, spec.vehicle, true, 6, N);
  const bool ok = result.usable() && report.collision_free;
  std::cout << fmt::format("  {}; files in {}\n",
                           !ok          ? "done, but NOT verified (see above)"
                           : certified ? "done: verified, collision-free and certified"
                                       : "done: verified and collision-free (not certified)",
                           a.out);
  return ok ? 0 : 1;
}

}  // namespace

Run add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo", "The whole pipeline on the paper's random map: map, path, corridor, plan, "
              "obstacle check, figures (or --scenario NAME: a built-in corridor problem)");
  auto a = std::make_shared<DemoArgs>();
  cmd->add_option("--out", a->out, "folder for the map, problem, trajectory and figures")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the random map")->capture_default_str();
  cmd->add_option("--scenario", a->scenario,
                  "plan a built-in problem instead: slot, tilted_slot, open_space or pitch_up");
  cmd->add_flag("--no-figures", [a](std::int64_t) { a->figures = false; },
                "skip the matplotlib figures (the swept body mesh is still written)");
  add_body_options(cmd, a->body_files);
  add_front_end_options(cmd, a->front_end, a->front);
  return [a]() {
    // Bad input is refused before anything is written.
    resolve_front_end(a->front_end, a->front);
    a->body = resolve_body(a->body_files);
    if (!a->scenario.empty() && (!a->body_files.vehicle_file.empty() || !a->body_files.template_file.empty()))
      throw InputError("", "--scenario", "a built-in scenario has its own vehicle: give --scenario "
                                         "or --vehicle / --template, not both");
    ProblemSpec spec;
    if (!a->scenario.empty()) spec = scenario_named(a->scenario);
    std::error_code ec;
    fs::create_directories(a->out, ec);
    if (ec || !fs::is_directory(a->out))
      throw InputError(a->out, "--out", "cannot create the folder: " + ec.message());
    return a->scenario.empty() ? run_pipeline(*a) : run_scenario(*a, std::move(spec));
  };
}

OMNITRAJ_COMMAND(5, add_demo_command);

}  // namespace omnitraj::cli
