// Path search on the occupancy grid: A* over the 26-connected cells (no corner cutting: a
// diagonal move needs every cell of the box it spans free), then shortening by line of sight.
// Every point of the result lies in a free cell, so it keeps the grid's clearance.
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

struct PathSearchOptions {
  // The heuristic is multiplied by 1 + tie_break: among equal-cost cells the one nearer the
  // goal is expanded first. The path is then at most that fraction longer than the shortest.
  double tie_break = 1e-3;
};

struct GridPath {
  std::vector<Vec3> points;   // start, cell centres, goal
  double length = 0.0;        // m, along points
  std::size_t expanded = 0;   // cells taken off the open list
};

// Throws PathNotFound when start or goal is in a blocked cell or outside the grid, or when no
// sequence of free cells joins them.
GridPath find_path(const OccupancyGrid& grid, const Vec3& start, const Vec3& goal,
                   const PathSearchOptions& options = {});

// The polyline through the fewest points of `path` whose segments stay in free cells (greedy:
// from each kept point, the farthest later point still in line of sight).
std::vector<Vec3> shorten_path(const OccupancyGrid& grid, const std::vector<Vec3>& path);

double polyline_length(const std::vector<Vec3>& points);

}  // namespace omnitraj
