#include "frontend/path_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

namespace omnitraj {
namespace {

struct Move {
  int dx, dy, dz;
  double cost;                                 // in cells
  std::vector<std::array<int, 3>> must_be_free;  // the other cells of the box it spans
};

std::vector<Move> moves_26() {
  std::vector<Move> moves;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy && !dz) continue;
        Move m{dx, dy, dz, std::sqrt(double(dx * dx + dy * dy + dz * dz)), {}};
        for (int a = 0; a <= std::abs(dx); ++a)
          for (int b = 0; b <= std::abs(dy); ++b)
            for (int c = 0; c <= std::abs(dz); ++c) {
              const std::array<int, 3> o{a * dx, b * dy, c * dz};
              if (o == std::array<int, 3>{0, 0, 0} || o == std::array<int, 3>{dx, dy, dz})
                continue;
              m.must_be_free.push_back(o);
            }
        moves.push_back(std::move(m));
      }
  return moves;
}

// Octile distance in 3-D (in cells): exact for 26-connected moves without obstacles.
double octile(int ax, int ay, int az, int bx, int by, int bz) {
  int d[3] = {std::abs(ax - bx), std::abs(ay - by), std::abs(az - bz)};
  std::sort(d, d + 3);  // d[0] <= d[1] <= d[2]
  return d[2] + (std::sqrt(2.0) - 1.0) * d[1] + (std::sqrt(3.0) - std::sqrt(2.0)) * d[0];
}

std::string where(const Vec3& p) { return fmt::format("({:.3g}, {:.3g}, {:.3g})", p.x(), p.y(), p.z()); }

}  // namespace

double polyline_length(const std::vector<Vec3>& points) {
  double len = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) len += (points[i] - points[i - 1]).norm();
  return len;
}

GridPath find_path(const OccupancyGrid& grid, const Vec3& start, const Vec3& goal,
                   const PathSearchOptions& options) {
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

  static const std::vector<Move> moves = moves_26();
  const auto& d = grid.dims();
  const std::size_t n = grid.size();
  std::vector<float> cost(n, std::numeric_limits<float>::infinity());
  std::vector<std::uint8_t> came(n, 255);  // index of the move that reached the cell
  std::vector<std::uint8_t> closed(n, 0);
  struct Open {
    float f;
    std::uint32_t idx;
    bool operator<(const Open& o) const { return f > o.f; }  // min-heap via std::push_heap
  };
  std::vector<Open> open;
  open.reserve(1 << 16);
  const double w = 1.0 + options.tie_break;
  const std::size_t s_idx = grid.index(s[0], s[1], s[2]), g_idx = grid.index(g[0], g[1], g[2]);
  cost[s_idx] = 0.0f;
  open.push_back({static_cast<float>(w * octile(s[0], s[1], s[2], g[0], g[1], g[2])),
                  static_cast<std::uint32_t>(s_idx)});
  GridPath result;
  bool found = s_idx == g_idx;
  while (!open.empty() && !found) {
    std::pop_heap(open.begin(), open.end());
    const std::size_t idx = open.back().idx;
    open.pop_back();
    if (closed[idx]) continue;
    closed[idx] = 1;
    ++result.expanded;
    if (idx == g_idx) {
      found = true;
      break;
    }
    const int i = static_cast<int>(idx % d[0]);
    const int j = static_cast<int>((idx / d[0]) % d[1]);
    const int k = static_cast<int>(idx / (static_cast<std::size_t>(d[0]) * d[1]));
    const float c0 = cost[idx];
    for (std::size_t m = 0; m < moves.size(); ++m) {
      const Move& mv = moves[m];
      const int ni = i + mv.dx, nj = j + mv.dy, nk = k + mv.dz;
      if (grid.blocked(ni, nj, nk)) continue;
      const std::size_t nidx = grid.index(ni, nj, nk);
      if (closed[nidx]) continue;
      const float c1 = c0 + static_cast<float>(mv.cost);
      if (!(c1 < cost[nidx])) continue;
      bool clear = true;
      for (const auto& o : mv.must_be_free)
        if (grid.blocked(i + o[0], j + o[1], k + o[2])) {
          clear = false;
          break;
        }
      if (!clear) continue;
      cost[nidx] = c1;
      came[nidx] = static_cast<std::uint8_t>(m);
      open.push_back({static_cast<float>(c1 + w * octile(ni, nj, nk, g[0], g[1], g[2])),
                      static_cast<std::uint32_t>(nidx)});
      std::push_heap(open.begin(), open.end());
    }
  }
  if (!found)
    throw PathNotFound(fmt::format(
        "no path from {} to {}: every route is blocked at clearance {:.3g} m (searched {} of {} "
        "free cells)",
        where(start), where(goal), grid.clearance(), result.expanded,
        grid.size() - grid.blocked_count()));

  // Walk back from the goal.
  std::vector<Vec3> cells;
  std::array<int, 3> c = g;
  while (true) {
    cells.push_back(grid.center(c[0], c[1], c[2]));
    const std::size_t idx = grid.index(c[0], c[1], c[2]);
    if (idx == s_idx) break;
    const Move& mv = moves[came[idx]];
    c = {c[0] - mv.dx, c[1] - mv.dy, c[2] - mv.dz};
  }
  std::reverse(cells.begin(), cells.end());
  // The exact end points replace the centres of their cells (same cell: still free).
  result.points = cells;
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
    // The farthest point in sight; the next point always is (A* moves do not cut corners,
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
  return out;
}

}  // namespace omnitraj
