// A path of the whole body in SE(3): positions and attitudes from start to goal such that the
// body, grown by a margin, touches nothing on the way (frontend/fcl_body_world.hpp), for
// passages the body passes only turned (a door narrower than its width, a window, a shaft
// entered from the side). The search is OMPL's (libompl-dev): a planner chosen by name in
// OMPL's SE(3) state space bounded by the map, every motion checked in steps of at most
// `motion_step` of any body point, stopped at the first solution or the time budget.
//
// Two things are ours, both about time: the samples are drawn mostly around a guide, the grid
// route (frontend/path_search.hpp) at the clearance of the body's half thickness, through
// which a turned body may pass (a share of them stays uniform, so the search is complete
// where the guide misleads); and the simplification is deterministic: the greedy shortcut by
// checked motions, then each joint's attitude relaxed towards its neighbours' and towards the
// start's where the motions stay free, then the shortcut again.
//
// Deterministic per seed: every random number the search draws comes from generators seeded
// from options.seed (our sampler's, the planner's own), except where a planner keeps one we
// cannot reach (bit_star) or plans in two threads (prm): se3_planner_deterministic().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "frontend/obstacle_map.hpp"

namespace omnitraj {

struct Se3SearchOptions {
  std::string planner = "rrt_connect";  // se3_planner_names()
  std::uint64_t seed = 1;
  double time_budget = 5.0;   // s for the planner; the simplification is not counted
  // m kept from every obstacle and the bounds at every checked state. The corridor grown
  // around the path needs its clearance + joint margin (0.02 + 0.07 m) and a little more.
  double margin = 0.10;
  // m: the search first finds a path with this margin (at most `margin`), where the openings
  // leave room, and then one with `margin` among the poses about it.
  double coarse_margin = 0.05;
  double motion_step = 0.1;   // m: the most any body point moves between two checked states
  double guide_share = 0.8;   // of the samples, drawn around the guide when there is one
  double guide_spread = 0.4;  // m, standard deviation of a guided sample about the guide
  double guide_resolution = 0.1;  // m, the guide grid's cell (coarser on maps above 2e6 cells)
};

struct Se3Path {
  std::vector<Vec3> positions;  // start, ..., goal
  std::vector<Vec4> attitudes;  // [w, x, y, z] at each position
  std::string planner;
  bool guided = false;         // a guide route was found and used
  int raw_states = 0;          // states of the planner's path before simplification
  double length = 0.0;         // m along the positions
  double rotation = 0.0;       // rad: the sum of the turns between consecutive attitudes
  int turns = 0;               // joints where the attitude changes by more than 10 degrees
  std::size_t checks = 0;      // collision tests asked of FCL
  double t_guide_ms = 0.0, t_search_ms = 0.0, t_simplify_ms = 0.0;
  double total_ms() const { return t_guide_ms + t_search_ms + t_simplify_ms; }
};

// The planners one may name, and whether a given one is deterministic per seed.
const std::vector<std::string>& se3_planner_names();
bool se3_planner_deterministic(const std::string& name);

// Throws PathNotFound (the message names the stage: "SE(3) search (rrt_connect)") when start
// or goal is not free or no path is found within the budget; std::invalid_argument on bad
// options or an unknown planner.
Se3Path find_se3_path(const ObstacleMap& map, const std::vector<Vec3>& shape, const Vec3& start,
                      const Vec4& start_attitude, const Vec3& goal, const Vec4& goal_attitude,
                      const Se3SearchOptions& options = {});

// The half-width of the body's hull across its thinnest direction (tried: its faces' normals):
// the clearance at which the guide route is searched.
double body_half_thickness(const std::vector<Vec3>& shape);

}  // namespace omnitraj
