// Map -> occupancy grid -> path -> corridor -> omnitraj-problem/1, with the time of each stage:
// what `omnitraj corridor`, `omnitraj demo` and `omnitraj bench paper` share.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "problem/problem_spec.hpp"
#include "frontend/corridor_generator.hpp"
#include "frontend/obstacle_map.hpp"
#include "frontend/path_search.hpp"
#include "frontend/se3_search.hpp"

namespace omnitraj {

// The settings written into generated problems: the planner's defaults except
//  - safety_margin 0.05 m (not 0.03): the optimiser aims 5 cm inside each polytope, so that the
//    soft corridor term, stopped early, still leaves the body within the 1 cm the check allows;
//  - function_tolerance 2e-4 (not 1e-5): on the paper's maps the cost is mostly the time term
//    (about 16 x 87 s), and the last 80 % of the iterations at 1e-5 shorten the flight by about
//    1.5 %. docs/frontend.md has the measurements.
Settings corridor_problem_settings();

// Which front end finds the path the corridor is grown around:
//   grid  the occupancy grid inflated by `clearance`, its path search and today's corridor
//         (generate_corridor); the optimiser finds the attitudes;
//   se3   the whole body's path in SE(3) (frontend/se3_search.hpp, OMPL) and the corridor
//         around the body swept along it (frontend/body_corridor.hpp); its attitudes start the
//         optimiser's joints;
//   automatic  the grid first; SE(3) where the grid finds no path or its corridor cannot hold
//         the body.
enum class FrontEnd { grid, se3, automatic };
const char* front_end_name(FrontEnd f);  // "grid", "se3", "auto"
// "grid", "se3" or "auto"; std::invalid_argument naming the choices otherwise.
FrontEnd parse_front_end(const std::string& name);
// Whether this build has the SE(3) front end (OMPL), and what it takes to have it.
bool se3_front_end_built();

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
  FrontEnd front_end = FrontEnd::grid;
  // The SE(3) front end: its search (the margin is raised to what the corridor needs: its
  // clearance + joint margin + 0.01 m), the corridor's poses along the path
  // (frontend/body_corridor.hpp) and the corridor's distance from the obstacles. That is less
  // than the grid's corridor keeps (corridor.clearance), because the openings it is for leave
  // the turned body a few centimetres: the body stays inside by the planner's safety margin,
  // and the check against the map itself still decides.
  Se3SearchOptions se3;
  double sweep_step = 0.1;               // m
  double se3_corridor_clearance = 0.02;  // m
};

struct FrontendResult {
  std::string front_end = "grid";  // the one whose corridor the problem has: "grid" or "se3"
  std::string grid_failure;        // automatic, when SE(3) served: why the grid did not
  GridPath grid_path;              // A* through cell centres (grid)
  std::vector<Vec3> path;          // the corridor's seeds: shortened grid path, or SE(3) path
  std::optional<Se3Path> se3;      // the SE(3) search's path (se3)
  Corridor corridor;
  ProblemSpec problem;             // ready for Planner / `omnitraj plan`
  std::array<int, 3> grid_dims{0, 0, 0};
  // Each stage's time; with `automatic` the grid's stages count also when they failed.
  double t_grid_ms = 0.0, t_search_ms = 0.0, t_se3_ms = 0.0, t_corridor_ms = 0.0;
  double frontend_ms() const { return t_grid_ms + t_search_ms + t_se3_ms; }  // to the path
  double path_length() const { return se3 ? se3->length : polyline_length(path); }
  int turns() const { return se3 ? se3->turns : 0; }  // joints turned by more than 10 degrees
};

// Throws PathNotFound or CorridorError (messages say what and where; with `automatic`, the
// SE(3) front end's, after the grid's reason). `vehicle` gives the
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
