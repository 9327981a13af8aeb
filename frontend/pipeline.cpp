#include "frontend/pipeline.hpp"

#include <algorithm>
#include <chrono>

#include <stdexcept>

#include <fmt/format.h>

#include "core/build_config.hpp"
#include "core/stopwatch.hpp"
#include "frontend/body_corridor.hpp"
#include "problem/problem_spec.hpp"

namespace omnitraj {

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

const char* front_end_name(FrontEnd f) {
  switch (f) {
    case FrontEnd::grid: return "grid";
    case FrontEnd::se3: return "se3";
    case FrontEnd::automatic: return "auto";
  }
  return "?";
}

FrontEnd parse_front_end(const std::string& name) {
  if (name == "grid") return FrontEnd::grid;
  if (name == "se3") return FrontEnd::se3;
  if (name == "auto") return FrontEnd::automatic;
  throw std::invalid_argument(fmt::format("unknown front end '{}' (known: grid, se3, auto)", name));
}

bool se3_front_end_built() { return build::kOmpl.built_in; }

namespace {

void fill_problem(FrontendResult& r, const Vec3& start, const Vec3& goal,
                  const FrontendOptions& options, const Vehicle& vehicle) {
  r.problem.vehicle = vehicle;
  r.problem.start.position = start;
  r.problem.start.attitude = options.start_attitude;
  r.problem.goal.position = goal;
  r.problem.goal.attitude = options.goal_attitude;
  r.problem.corridor = corridor_specs(r.corridor);
  r.problem.penalties = default_penalties();
  r.problem.settings = options.settings;
}

void grid_front_end(const ObstacleMap& map, const Vec3& start, const Vec3& goal,
                    const FrontendOptions& options, const Vehicle& vehicle, FrontendResult& r) {
  auto t0 = std::chrono::steady_clock::now();
  const OccupancyGrid grid(map, options.resolution, options.clearance);
  r.grid_dims = grid.dims();
  r.t_grid_ms += ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  try {
    r.grid_path = find_path(grid, start, goal, options.search);
    r.path = shorten_path(grid, r.grid_path.points);
  } catch (...) {
    r.t_search_ms += ms_since(t0);
    throw;
  }
  r.t_search_ms += ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  try {
    CorridorOptions co = options.corridor;
    co.joint_margin = std::max(co.joint_margin, options.settings.safety_margin + 0.02);
    r.corridor = generate_corridor(map, r.path, vehicle.shape, co, options.start_attitude,
                                   options.goal_attitude);
  } catch (...) {
    r.t_corridor_ms += ms_since(t0);
    throw;
  }
  fill_problem(r, start, goal, options, vehicle);
  r.front_end = "grid";
  r.t_corridor_ms += ms_since(t0);
}

void se3_front_end(const ObstacleMap& map, const Vec3& start, const Vec3& goal,
                   const FrontendOptions& options, const Vehicle& vehicle, FrontendResult& r) {
#if OMNITRAJ_WITH_OMPL
  BodyCorridorOptions bo;
  bo.corridor = options.corridor;
  bo.corridor.clearance = options.se3_corridor_clearance;
  bo.corridor.joint_margin =
      std::max(bo.corridor.joint_margin, options.settings.safety_margin + 0.02);
  bo.segment_margin = options.settings.safety_margin + 0.01;
  bo.sweep_step = options.sweep_step;
  Se3SearchOptions so = options.se3;
  // The corridor needs the swept body this far from every obstacle; search with a little more.
  so.margin = std::max(so.margin, bo.corridor.clearance + bo.corridor.joint_margin + 0.01);
  auto t0 = std::chrono::steady_clock::now();
  try {
    r.se3 = find_se3_path(map, vehicle.shape, start, options.start_attitude, goal,
                          options.goal_attitude, so);
  } catch (...) {
    r.t_se3_ms += ms_since(t0);
    throw;
  }
  r.t_se3_ms += ms_since(t0);
  r.path = r.se3->positions;
  t0 = std::chrono::steady_clock::now();
  try {
    r.corridor = generate_body_corridor(map, r.se3->positions, r.se3->attitudes, vehicle.shape, bo);
  } catch (...) {
    r.t_corridor_ms += ms_since(t0);
    throw;
  }
  fill_problem(r, start, goal, options, vehicle);
  for (const BodyFit& j : r.corridor.joints)
    r.problem.corridor_joints.push_back(CorridorJoint{j.position, j.attitude});
  r.front_end = "se3";
  r.t_corridor_ms += ms_since(t0);
#else
  (void)map, (void)start, (void)goal, (void)options, (void)vehicle, (void)r;
  throw std::invalid_argument(std::string("--front-end se3: ") + build::kOmpl.what_it_takes);
#endif
}

}  // namespace

FrontendResult run_frontend(const ObstacleMap& map, const Vec3& start, const Vec3& goal,
                            const FrontendOptions& options, const Vehicle& vehicle) {
  FrontendResult r;
  switch (options.front_end) {
    case FrontEnd::grid:
      grid_front_end(map, start, goal, options, vehicle, r);
      break;
    case FrontEnd::se3:
      se3_front_end(map, start, goal, options, vehicle, r);
      break;
    case FrontEnd::automatic:
      try {
        grid_front_end(map, start, goal, options, vehicle, r);
      } catch (const std::runtime_error& e) {  // PathNotFound, CorridorError
        if (!dynamic_cast<const PathNotFound*>(&e) && !dynamic_cast<const CorridorError*>(&e))
          throw;
        r.grid_failure = e.what();
        if (!se3_front_end_built())
          throw PathNotFound(fmt::format("{} (and the SE(3) front end is not built in: {})",
                                         e.what(), build::kOmpl.what_it_takes));
        try {
          se3_front_end(map, start, goal, options, vehicle, r);
        } catch (const PathNotFound& f) {
          throw PathNotFound(fmt::format("grid: {}; then {}", e.what(), f.what()));
        } catch (const CorridorError& f) {
          throw CorridorError(fmt::format("grid: {}; then {}", e.what(), f.what()));
        }
      }
      break;
  }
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
