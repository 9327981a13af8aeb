// Map -> occupancy grid -> path -> corridor -> omnitraj-problem/1, with the time of each stage:
// what `omnitraj corridor`, `omnitraj demo` and `omnitraj bench paper` share.
#pragma once

#include <array>
#include <vector>

#include "problem/problem_spec.hpp"
#include "frontend/corridor_generator.hpp"
#include "frontend/obstacle_map.hpp"
#include "frontend/path_search.hpp"

namespace omnitraj {

// The settings written into generated problems: the planner's defaults except
//  - safety_margin 0.05 m (not 0.03): the optimiser aims 5 cm inside each polytope, so that the
//    soft corridor term, stopped early, still leaves the body within the 1 cm the check allows;
//  - function_tolerance 2e-4 (not 1e-5): on the paper's maps the cost is mostly the time term
//    (about 16 x 87 s), and the last 80 % of the iterations at 1e-5 shorten the flight by about
//    1.5 %. docs/frontend.md has the measurements.
Settings corridor_problem_settings();

struct FrontendOptions {
  double resolution = 0.2;  // m, grid cell
  // m the path keeps from obstacles and bounds. Every polytope then holds the ball of radius
  // clearance - corridor.clearance around its segment. The body (circumradius 0.73 m) would
  // fit in any attitude with clearance >= 0.82 m (0.73 + 0.05 + the planner's 0.03 + the ring
  // cover's excess), but that closes too many gaps of the paper's maps; at 0.6 m the level
  // body still fits between obstacles (half-width 0.5 m + 0.08 m) and the overlaps are checked.
  double clearance = 0.6;
  PathSearchOptions search;
  CorridorOptions corridor;  // joint_margin is raised to settings.safety_margin + 0.02 if less
  Settings settings = corridor_problem_settings();  // go into the problem as they are
  // The body's attitudes at start and goal ([w, x, y, z]): the corridor must hold the body
  // there at them, and the problem starts and ends at them.
  Vec4 start_attitude = Vec4(1, 0, 0, 0), goal_attitude = Vec4(1, 0, 0, 0);
};

struct FrontendResult {
  GridPath grid_path;              // A* through cell centres
  std::vector<Vec3> path;          // shortened: the corridor's seeds
  Corridor corridor;
  ProblemSpec problem;             // ready for Planner / `omnitraj plan`
  std::array<int, 3> grid_dims{0, 0, 0};
  double t_grid_ms = 0.0, t_search_ms = 0.0, t_corridor_ms = 0.0;
  double frontend_ms() const { return t_grid_ms + t_search_ms; }  // grid + A* + shortening
};

// Throws PathNotFound or CorridorError (messages say what and where). `vehicle` gives the
// body, options.start_attitude and goal_attitude its attitudes at the ends.
FrontendResult run_frontend(const ObstacleMap& map, const Vec3& start, const Vec3& goal,
                            const FrontendOptions& options, const Vehicle& vehicle);
// The same with `settings` in place of options.settings.
FrontendResult run_frontend(const ObstacleMap& map, const Vec3& start, const Vec3& goal,
                            const FrontendOptions& options, const Vehicle& vehicle,
                            const Settings& settings);

// The corridor as the problem file stores it: the planes each polytope keeps.
std::vector<PolytopeSpec> corridor_specs(const Corridor& corridor);

}  // namespace omnitraj
