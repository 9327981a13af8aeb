// Path search on the occupancy grid: A* or jump point search over the 26-connected cells (no
// corner cutting: a diagonal move needs every cell of the box it spans free), then shortening
// by line of sight and pulling the polyline taut. Every point of the result lies in a free
// cell, so it keeps the grid's clearance.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "frontend/occupancy_grid.hpp"

namespace omnitraj {

// No path exists (or start/goal are blocked); the message says which and why.
class PathNotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class PathAlgorithm {
  a_star,      // A* over every cell, with tie_break and weight below
  jump_point,  // jump point search (frontend/jump_point_search.hpp): always a shortest grid
               // path (tie_break is not used: among equal f it takes the cell nearer the goal
               // without inflating the heuristic), about a tenth of the cells on the open list
               // and 2.5 times as fast on the paper's maps (bench/README.md)
};

struct PathSearchOptions {
  PathAlgorithm algorithm = PathAlgorithm::jump_point;
  // A* only. The heuristic is multiplied by 1 + tie_break: among equal-cost cells the one
  // nearer the goal is expanded first. The path is then at most that fraction longer than the
  // shortest.
  double tie_break = 1e-3;
  // Weighted A* (>= 1): the heuristic is also multiplied by `weight`. Above 1 the search
  // expands far fewer cells but may go round an obstacle on the longer side (the grid path
  // is at most `weight` times the shortest; docs/frontend.md has the measurements). 1 keeps
  // the shortest grid path. A* only: jump_point throws std::invalid_argument unless it is 1.
  double weight = 1.0;
};

struct GridPath {
  std::vector<Vec3> points;   // start, cell centres, goal
  double length = 0.0;        // m, along points
  std::size_t expanded = 0;   // cells taken off the open list (jump points for jump_point)
  std::size_t scanned = 0;    // jump_point: cells its runs stepped onto (0 for A*)
};

// Throws PathNotFound when start or goal is in a blocked cell or outside the grid, or when no
// sequence of free cells joins them.
GridPath find_path(const OccupancyGrid& grid, const Vec3& start, const Vec3& goal,
                   const PathSearchOptions& options = {});

// A short polyline from `path`'s start to its end whose segments stay in free cells: the
// greedy line-of-sight shortening (from each kept point, the farthest later point of `path`
// still in sight), then pull_taut().
std::vector<Vec3> shorten_path(const OccupancyGrid& grid, const std::vector<Vec3>& path);

// Shortens the polyline in place, keeping its ends and every segment in free cells: drops a
// point whose neighbours see each other, and moves each other point as far as its segments
// stay free towards the line between its neighbours; `passes` times at most.
void pull_taut(const OccupancyGrid& grid, std::vector<Vec3>& points, int passes = 20);

double polyline_length(const std::vector<Vec3>& points);

}  // namespace omnitraj
