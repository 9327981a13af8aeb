// A lower bound on the path search's distance to the goal, from the grid's columns: the
// shortest distance in the plane from a column (x, y) to the goal's column, moving between
// columns that hold at least one free cell, 8-connected without cutting corners (costs 1 and
// sqrt 2, in cells).
//
// Why it bounds the 26-connected distance from below: a legal move (dx, dy, dz) costs at least
// sqrt(dx^2 + dy^2); its target's column holds a free cell, and so do the columns of the cells
// of its box, which a diagonal step in the plane needs free. So every grid path projects onto
// a path of columns that is no longer, and a move changes the bound by at most its cost (the
// bound is consistent). Where obstacles span the grid's height (the paper's cylinders, walls)
// it is far above the straight-line distance, and the search it guides expands a small part
// of the cells that the straight-line bound lets through.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace omnitraj {

class ColumnDistance {
 public:
  // `open` holds X * Y flags, row-major (column x + X y): nonzero where the column has a free
  // cell. Columns on the rectangle's edge must be closed and the goal's column open.
  void compute(const std::uint8_t* open, int X, int Y, std::size_t goal_column);

  // The bound at a column: the distance, lowered by 1e-12 of itself so that the rounding of
  // its sums never lifts it above the exact value; kFar where the goal's column cannot be
  // reached (no grid path can reach the goal from there).
  double operator[](std::size_t column) const { return bound_[column]; }

  static constexpr double kFar = 1e15;

 private:
  std::vector<double> bound_;
  std::vector<std::uint8_t> done_;
  std::vector<std::pair<double, std::uint32_t>> queue_[2];  // straight and diagonal steps
};

}  // namespace omnitraj
