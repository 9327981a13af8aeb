#include "frontend/pipeline.hpp"

#include <algorithm>
#include <chrono>

#include "problem/problem_spec.hpp"

namespace omnitraj {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<PolytopeSpec> corridor_specs(const Corridor& corridor) {
  std::vector<PolytopeSpec> out;
  for (const ConvexPolytope& p : corridor.polytopes) out.push_back({p.normals, p.offsets});
  return out;
}

Settings corridor_problem_settings() {
  Settings s;
  s.safety_margin = 0.05;
  s.function_tolerance = 2e-4;
  return s;
}

FrontendResult run_frontend(const ObstacleMap& map, const Vec3& start, const Vec3& goal,
                            const FrontendOptions& options, const Vehicle& vehicle) {
  FrontendResult r;
  auto t0 = std::chrono::steady_clock::now();
  const OccupancyGrid grid(map, options.resolution, options.clearance);
  r.grid_dims = grid.dims();
  r.t_grid_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  r.grid_path = find_path(grid, start, goal, options.search);
  r.path = shorten_path(grid, r.grid_path.points);
  r.t_search_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  CorridorOptions co = options.corridor;
  co.joint_margin = std::max(co.joint_margin, options.settings.safety_margin + 0.02);
  r.corridor = generate_corridor(map, r.path, vehicle.shape, co, options.start_attitude,
                                 options.goal_attitude);
  r.problem.vehicle = vehicle;
  r.problem.start.position = start;
  r.problem.start.attitude = options.start_attitude;
  r.problem.goal.position = goal;
  r.problem.goal.attitude = options.goal_attitude;
  r.problem.corridor = corridor_specs(r.corridor);
  r.problem.penalties = default_penalties();
  r.problem.settings = options.settings;
  r.t_corridor_ms = ms_since(t0);
  return r;
}

FrontendResult run_frontend(const ObstacleMap& map, const Vec3& start, const Vec3& goal,
                            const FrontendOptions& options, const Vehicle& vehicle,
                            const Settings& settings) {
  FrontendOptions o = options;
  o.settings = settings;
  return run_frontend(map, start, goal, o, vehicle);
}

}  // namespace omnitraj
