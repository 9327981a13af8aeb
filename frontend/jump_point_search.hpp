// Jump point search (the idea of Harabor and Grastien, worked out here for find_path's move
// model: 26 neighbours, no corner cutting, costs 1, sqrt 2, sqrt 3) on the occupancy grid. It
// returns a shortest grid path, of the same cost as A* with an admissible heuristic, but puts
// only "jump points" on the open list: between them it runs along straight and diagonal lines
// without touching the heap. jump_point_search.cpp and docs/frontend.md explain the pruning
// and why it keeps the shortest path.
//
// Used by find_path (frontend/path_search.hpp) when PathSearchOptions::algorithm is
// jump_point; the rest of the project calls find_path.
#pragma once

#include <cstddef>
#include <vector>

#include "frontend/occupancy_grid.hpp"

namespace omnitraj {

struct JumpPointResult {
  bool found = false;
  std::vector<std::size_t> cells;  // storage indices, start to goal, consecutive cells adjacent
  std::size_t expanded = 0;        // jump points taken off the open list
  std::size_t scanned = 0;         // cells the jumps stepped onto
};

// Searches from storage index `start` to `goal` (both free cells; the grid has at most 2^32 - 1
// storage cells). Among cells of equal f the one nearer the goal is expanded first.
JumpPointResult jump_point_search(const OccupancyGrid& grid, std::size_t start,
                                  std::size_t goal);

}  // namespace omnitraj
