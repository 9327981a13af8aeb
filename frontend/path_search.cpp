#include "frontend/path_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "frontend/indexed_heap.hpp"
#include "frontend/jump_point_search.hpp"
#include "frontend/large_buffer.hpp"

namespace omnitraj {
namespace {

// The 26 moves. A move is allowed when its target and the other cells of the box it spans
// are free: `need` has a bit for each of those neighbours (bit n for neighbour n, numbered
// like the moves), so one test against the mask of free neighbours decides it.
struct Move {
  int dx, dy, dz;
  float cost;          // in cells
  std::uint32_t need;  // neighbours that must be free
};

int neighbour_number(int dx, int dy, int dz) {
  const int n = (dz + 1) * 9 + (dy + 1) * 3 + (dx + 1);  // 0..26, 13 is the cell itself
  return n < 13 ? n : n - 1;
}

std::array<Move, 26> moves_26() {
  std::array<Move, 26> moves{};
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy && !dz) continue;
        Move m{dx, dy, dz, static_cast<float>(std::sqrt(double(dx * dx + dy * dy + dz * dz))), 0};
        for (int a = 0; a <= std::abs(dx); ++a)
          for (int b = 0; b <= std::abs(dy); ++b)
            for (int c = 0; c <= std::abs(dz); ++c)
              if (a || b || c) m.need |= 1u << neighbour_number(a * dx, b * dy, c * dz);
        moves[neighbour_number(dx, dy, dz)] = m;
      }
  return moves;
}

// Octile distance in 3-D (in cells): exact for 26-connected moves without obstacles.
double octile(const std::array<int, 3>& a, const std::array<int, 3>& b) {
  const int x = std::abs(a[0] - b[0]), y = std::abs(a[1] - b[1]), z = std::abs(a[2] - b[2]);
  const int hi = std::max({x, y, z}), lo = std::min({x, y, z}), mid = x + y + z - hi - lo;
  constexpr double kSqrt2 = 1.4142135623730951, kSqrt3 = 1.7320508075688772;
  return hi + (kSqrt2 - 1.0) * mid + (kSqrt3 - kSqrt2) * lo;
}

std::string where(const Vec3& p) { return fmt::format("({:.3g}, {:.3g}, {:.3g})", p.x(), p.y(), p.z()); }

}  // namespace

double polyline_length(const std::vector<Vec3>& points) {
  double len = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) len += (points[i] - points[i - 1]).norm();
  return len;
}

namespace {

// A* over the 26-connected cells: the storage indices from s_idx to g_idx (empty when there
// is no path), and the number of cells expanded.
std::vector<std::size_t> a_star(const OccupancyGrid& grid, std::size_t s_idx, std::size_t g_idx,
                                double w, std::size_t& expanded) {
  static const std::array<Move, 26> moves = moves_26();
  std::array<std::ptrdiff_t, 26> step;
  for (int n = 0; n < 26; ++n) step[n] = grid.offset(moves[n].dx, moves[n].dy, moves[n].dz);
  const std::uint8_t* blocked = grid.cells();  // the border is blocked: no bounds checks

  // Per cell: `came` is 0 until the cell is reached, then 1 + the move that reached it, with
  // kClosed set once it is expanded; `cost` is meaningful only where came != 0 (so only
  // `came` needs clearing).
  constexpr std::uint8_t kClosed = 0x80;
  const std::size_t n = grid.storage_size();
  thread_local LargeBuffer<float> cost_buffer;
  thread_local LargeBuffer<std::uint8_t> came_buffer;
  thread_local LargeBuffer<std::uint32_t> position_buffer;
  float* cost = cost_buffer.reserve(n);
  std::uint8_t* came = came_buffer.reserve(n);
  std::fill(came, came + n, std::uint8_t{0});
  IndexedHeap open(position_buffer.reserve(n));
  const auto g = grid.cell_at(g_idx);
  auto h = [&](const std::array<int, 3>& c) { return static_cast<float>(w * octile(c, g)); };
  cost[s_idx] = 0.0f;
  came[s_idx] = 1;  // reached (its move is never read: the walk back stops at the start)
  open.push(h(grid.cell_at(s_idx)), static_cast<std::uint32_t>(s_idx));
  bool found = s_idx == g_idx;
  while (!open.empty() && !found) {
    const std::size_t idx = open.pop();
    came[idx] |= kClosed;
    ++expanded;
    if (idx == g_idx) {
      found = true;
      break;
    }
    std::uint32_t free_cells = 0;
    for (int m = 0; m < 26; ++m) free_cells |= std::uint32_t{!blocked[idx + step[m]]} << m;
    const float c0 = cost[idx];
    const auto c = grid.cell_at(idx);
    for (int m = 0; m < 26; ++m) {
      if (moves[m].need & ~free_cells) continue;
      const std::size_t nidx = idx + step[m];
      const std::uint8_t state = came[nidx];
      if (state & kClosed) continue;
      const float c1 = c0 + moves[m].cost;
      if (state && !(c1 < cost[nidx])) continue;
      cost[nidx] = c1;
      came[nidx] = static_cast<std::uint8_t>(m + 1);
      const float f = c1 + h({c[0] + moves[m].dx, c[1] + moves[m].dy, c[2] + moves[m].dz});
      if (state)
        open.decrease(f, static_cast<std::uint32_t>(nidx));
      else
        open.push(f, static_cast<std::uint32_t>(nidx));
    }
  }
  std::vector<std::size_t> cells;
  if (!found) return cells;
  // Walk back from the goal.
  for (std::size_t idx = g_idx;; idx -= step[(came[idx] & ~kClosed) - 1]) {
    cells.push_back(idx);
    if (idx == s_idx) break;
  }
  std::reverse(cells.begin(), cells.end());
  return cells;
}

}  // namespace

GridPath find_path(const OccupancyGrid& grid, const Vec3& start, const Vec3& goal,
                   const PathSearchOptions& options) {
  if (!(options.weight >= 1.0) || !(options.tie_break >= 0.0))
    throw std::invalid_argument("path search: need weight >= 1 and tie_break >= 0");
  if (options.algorithm == PathAlgorithm::jump_point && options.weight != 1.0)
    throw std::invalid_argument(
        "path search: weight is weighted A*'s; jump point search needs weight 1");
  const auto s = grid.cell_of(start), g = grid.cell_of(goal);
  auto check_end = [&](const std::array<int, 3>& c, const Vec3& p, const char* which) {
    if (!grid.inside(c[0], c[1], c[2]))
      throw PathNotFound(fmt::format("the {} {} is outside the map", which, where(p)));
    if (grid.blocked(c[0], c[1], c[2]))
      throw PathNotFound(fmt::format(
          "the {} {} is within {:.3g} m (the clearance) of an obstacle or the map's bounds",
          which, where(p), grid.clearance()));
  };
  check_end(s, start, "start");
  check_end(g, goal, "goal");
  if (grid.storage_size() > std::numeric_limits<std::uint32_t>::max())
    throw PathNotFound("path search: the grid has more than 2^32 cells");

  const double w = options.weight * (1.0 + options.tie_break);
  const std::size_t s_idx = grid.index(s[0], s[1], s[2]), g_idx = grid.index(g[0], g[1], g[2]);
  GridPath result;
  std::vector<std::size_t> cells;
  if (options.algorithm == PathAlgorithm::jump_point) {
    JumpPointResult r = jump_point_search(grid, s_idx, g_idx);
    cells = std::move(r.cells);
    result.expanded = r.expanded;
    result.scanned = r.scanned;
  } else {
    cells = a_star(grid, s_idx, g_idx, w, result.expanded);
  }
  if (cells.empty()) {
    const std::size_t free_cells = grid.cell_count() - grid.blocked_count();
    const std::string searched =
        options.algorithm == PathAlgorithm::jump_point
            ? fmt::format("{} jump points expanded, {} steps taken, {} free cells", result.expanded,
                          result.scanned, free_cells)
            : fmt::format("searched {} of {} free cells", result.expanded, free_cells);
    throw PathNotFound(
        fmt::format("no path from {} to {}: every route is blocked at clearance {:.3g} m ({})",
                    where(start), where(goal), grid.clearance(), searched));
  }

  // The exact end points replace the centres of their cells (same cell: still free).
  for (const std::size_t idx : cells) {
    const auto c = grid.cell_at(idx);
    result.points.push_back(grid.center(c[0], c[1], c[2]));
  }
  result.points.front() = start;
  result.points.back() = goal;
  if (result.points.size() == 1) result.points.push_back(goal);
  result.length = polyline_length(result.points);
  return result;
}

std::vector<Vec3> shorten_path(const OccupancyGrid& grid, const std::vector<Vec3>& path) {
  if (path.size() <= 2) return path;
  std::vector<Vec3> out{path.front()};
  std::size_t anchor = 0;
  while (anchor + 1 < path.size()) {
    // The farthest point in sight; the next point always is (grid moves do not cut corners,
    // and the end points share their cells with the first and last centres).
    std::size_t best = anchor + 1;
    for (std::size_t k = path.size() - 1; k > anchor + 1; --k)
      if (grid.segment_free(path[anchor], path[k])) {
        best = k;
        break;
      }
    out.push_back(path[best]);
    anchor = best;
  }
  pull_taut(grid, out);
  return out;
}

void pull_taut(const OccupancyGrid& grid, std::vector<Vec3>& points, int passes) {
  // Moving b towards the foot t of its perpendicular on a-c shortens |a b| + |b c| all the
  // way (the sum is convex along that line and least at t); bisection finds how far both
  // segments stay free.
  for (int pass = 0; pass < passes && points.size() > 2; ++pass) {
    const double before = polyline_length(points);
    for (std::size_t i = 1; i + 1 < points.size();) {
      const Vec3 &a = points[i - 1], &c = points[i + 1];
      if (grid.segment_free(a, c)) {
        points.erase(points.begin() + static_cast<std::ptrdiff_t>(i));
        continue;
      }
      const Vec3 b = points[i];
      const Vec3 ac = c - a;
      const Vec3 t = a + ac * std::clamp((b - a).dot(ac) / ac.squaredNorm(), 0.0, 1.0);
      double lo = 0.0, hi = 1.0;
      for (int k = 0; k < 10; ++k) {
        const double mid = 0.5 * (lo + hi);
        const Vec3 q = b + mid * (t - b);
        (grid.segment_free(a, q) && grid.segment_free(q, c) ? lo : hi) = mid;
      }
      if (lo > 0.0) points[i] = b + lo * (t - b);
      ++i;
    }
    if (before - polyline_length(points) < 1e-4 * grid.resolution()) break;
  }
}

}  // namespace omnitraj
