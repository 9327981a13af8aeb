// ColumnDistance, the jump point search's bound from the grid's columns: the distances are
// Dijkstra's (tests/support/grid_dijkstra.hpp, with a heap), unreachable columns get kFar, and
// the bound never exceeds the grid's own 26-connected distance to the goal, on grids with
// pillars as tall as the grid (where it does most) and with obstacles that leave columns open.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "frontend/column_distance.hpp"
#include "frontend/occupancy_grid.hpp"
#include "support/grid_dijkstra.hpp"

namespace omnitraj {
namespace {

// Distances in the plane between open columns, 8 neighbours, a diagonal step needing both
// columns beside it open.
std::vector<double> plane_dijkstra(const std::vector<std::uint8_t>& open, int X, int Y,
                                   std::size_t goal) {
  auto at = [&](int i, int j) { return open[std::size_t{1} * j * X + i] != 0; };
  return testing::dijkstra_all(open.size(), goal, [&](std::size_t u, const auto& relax) {
    const int x = static_cast<int>(u % X), y = static_cast<int>(u / X);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((!dx && !dy) || nx < 0 || ny < 0 || nx >= X || ny >= Y) continue;
        if (at(nx, ny) && at(nx, y) && at(x, ny))
          relax(std::size_t{1} * ny * X + nx, std::sqrt(double(dx * dx + dy * dy)));
      }
  });
}

TEST(ColumnDistance, EqualsDijkstraInThePlane) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int reached = 0, far = 0;
  ColumnDistance cd;  // reused, as the search reuses it
  for (int round = 0; round < 60; ++round) {
    const int X = 3 + static_cast<int>(rng() % 60), Y = 3 + static_cast<int>(rng() % 60);
    const double density = 0.5 * u(rng);
    std::vector<std::uint8_t> open(std::size_t{1} * X * Y, 0);
    std::vector<std::size_t> cells;
    for (int y = 1; y + 1 < Y; ++y)
      for (int x = 1; x + 1 < X; ++x)
        if (u(rng) >= density) {
          open[std::size_t{1} * y * X + x] = 1;
          cells.push_back(std::size_t{1} * y * X + x);
        }
    if (cells.empty()) continue;
    const std::size_t goal = cells[rng() % cells.size()];
    cd.compute(open.data(), X, Y, goal);
    const std::vector<double> want = plane_dijkstra(open, X, Y, goal);
    for (std::size_t c = 0; c < open.size(); ++c) {
      if (!std::isfinite(want[c])) {
        if (open[c]) EXPECT_EQ(cd[c], ColumnDistance::kFar) << "round " << round << " column " << c;
        far += open[c] != 0;
        continue;
      }
      ++reached;
      EXPECT_LE(cd[c], want[c]) << "round " << round << " column " << c;
      EXPECT_NEAR(cd[c], want[c], 1e-9 * (1.0 + want[c])) << "round " << round << " column " << c;
    }
  }
  EXPECT_GT(reached, 20000);
  EXPECT_GT(far, 500);  // open columns cut off from the goal
}

TEST(ColumnDistance, NeverAboveTheGridDistance) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0, above_straight_line = 0;
  ColumnDistance cd;
  for (int round = 0; round < 24; ++round) {
    const int nx = 8 + static_cast<int>(rng() % 20), ny = 8 + static_cast<int>(rng() % 20),
              nz = 3 + static_cast<int>(rng() % 6);
    ObstacleMap m;
    m.lo = Vec3::Zero(), m.hi = Vec3(nx, ny, nz);
    const int solids = 4 + static_cast<int>(rng() % 12);
    for (int b = 0; b < solids; ++b) {
      Box box;
      box.min = Vec3(nx * u(rng), ny * u(rng), 0.0);
      box.max = box.min + Vec3(0.5 + 3 * u(rng), 0.5 + 3 * u(rng), 0.0);
      if (round % 2 == 0 || b % 2 == 0) {
        box.max.z() = nz;  // a pillar as tall as the grid: it closes its columns
      } else {
        box.min.z() = nz * u(rng);  // floating: its columns stay open
        box.max.z() = box.min.z() + 0.5 + 2 * u(rng);
      }
      m.boxes.push_back(box);
    }
    const OccupancyGrid g(m, 0.5, 0.0);
    const auto& dims = g.dims();
    const int X = dims[0] + 2, Y = dims[1] + 2;
    std::vector<std::uint8_t> open(std::size_t{1} * X * Y, 0);
    std::vector<std::array<int, 3>> free_cells;
    for (int k = 0; k < dims[2]; ++k)
      for (int j = 0; j < dims[1]; ++j)
        for (int i = 0; i < dims[0]; ++i)
          if (!g.blocked(i, j, k)) {
            open[std::size_t{1} * (j + 1) * X + (i + 1)] = 1;
            free_cells.push_back({i, j, k});
          }
    if (free_cells.empty()) continue;
    const auto goal = free_cells[rng() % free_cells.size()];
    cd.compute(open.data(), X, Y, std::size_t{1} * (goal[1] + 1) * X + (goal[0] + 1));
    const std::vector<double> dist = testing::grid_distances(g, g.index(goal[0], goal[1], goal[2]));
    for (const auto& c : free_cells) {
      const double bound = cd[std::size_t{1} * (c[1] + 1) * X + (c[0] + 1)];
      const double d = dist[g.index(c[0], c[1], c[2])];
      ASSERT_LE(bound, d) << "round " << round << " cell " << c[0] << " " << c[1] << " " << c[2];
      if (std::isfinite(d)) {
        ++checked;
        const double dx = std::abs(c[0] - goal[0]), dy = std::abs(c[1] - goal[1]),
                     dz = std::abs(c[2] - goal[2]);
        const double hi = std::max({dx, dy, dz}), lo = std::min({dx, dy, dz});
        const double straight = hi + (std::sqrt(2.0) - 1) * (dx + dy + dz - hi - lo) +
                                (std::sqrt(3.0) - std::sqrt(2.0)) * lo;
        above_straight_line += bound > straight + 1e-9;
      }
    }
  }
  EXPECT_GT(checked, 20000);
  EXPECT_GT(above_straight_line, 2000);  // it does bound more than the straight line
}

}  // namespace
}  // namespace omnitraj
