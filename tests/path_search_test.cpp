// Path search: the inflated grid keeps its promise (every point of a free cell has the
// clearance), A* finds the way around and through a wall, is as short as an independent
// Dijkstra on the same graph (up to its tie-break), says clearly when there is no way, and the
// shortened path keeps the clearance everywhere along its segments.
#include <cmath>
#include <queue>
#include <random>

#include <gtest/gtest.h>

#include "frontend/indexed_heap.hpp"
#include "frontend/occupancy_grid.hpp"
#include "frontend/path_search.hpp"
#include "frontend/random_map.hpp"

namespace omnitraj {
namespace {

// A wall x in [4, 5] across the whole map, with a square hole (y, z in [hy0, hy1] x [hz0, hz1])
// when hole is true.
ObstacleMap wall_map(bool hole) {
  ObstacleMap m;
  m.lo = Vec3(0, 0, 0), m.hi = Vec3(10, 8, 4);
  const double hy0 = 3.0, hy1 = 5.0, hz0 = 1.0, hz1 = 3.0;
  if (!hole) {
    m.boxes.push_back({Vec3(4, -1, -1), Vec3(5, 9, 5)});
    return m;
  }
  m.boxes.push_back({Vec3(4, -1, -1), Vec3(5, hy0, 5)});   // left of the hole
  m.boxes.push_back({Vec3(4, hy1, -1), Vec3(5, 9, 5)});    // right
  m.boxes.push_back({Vec3(4, hy0, -1), Vec3(5, hy1, hz0)}); // below
  m.boxes.push_back({Vec3(4, hy0, hz1), Vec3(5, hy1, 5)});  // above
  return m;
}

double clearance_of(const ObstacleMap& m, const Vec3& p) {
  const double bounds = std::min((p - m.lo).minCoeff(), (m.hi - p).minCoeff());
  return std::min(bounds, distance_to_obstacles(m, p));
}

// Samples along every segment of the polyline, 1 cm apart.
std::vector<Vec3> along(const std::vector<Vec3>& pts) {
  std::vector<Vec3> out;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const int n = std::max(1, static_cast<int>((pts[i + 1] - pts[i]).norm() / 0.01));
    for (int k = 0; k <= n; ++k) out.push_back(pts[i] + (pts[i + 1] - pts[i]) * (double(k) / n));
  }
  return out;
}

TEST(OccupancyGrid, EveryPointOfAFreeCellHasTheClearance) {
  const ObstacleMap m = [] {
    RandomMapOptions o;
    o.size = Vec3(12, 10, 4);
    o.cylinders = 20, o.rings = 4, o.seed = 11;
    ObstacleMap r = random_map(o);
    r.boxes.push_back({Vec3(6, 6, 0), Vec3(7, 7.5, 2)});
    return r;
  }();
  const double c = 0.4;
  const OccupancyGrid g(m, 0.2, c);
  EXPECT_EQ(g.dims()[0], 60);
  EXPECT_EQ(g.dims()[1], 50);
  EXPECT_EQ(g.dims()[2], 20);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int free_seen = 0, blocked_seen = 0;
  for (int n = 0; n < 20000; ++n) {
    const Vec3 p(12 * u(rng), 10 * u(rng), 4 * u(rng));
    if (g.point_free(p)) {
      ++free_seen;
      ASSERT_GE(clearance_of(m, p), c - 1e-12) << p.transpose();
    } else {
      ++blocked_seen;
    }
  }
  EXPECT_GT(free_seen, 1000);
  EXPECT_GT(blocked_seen, 1000);
  // And blocked means: the centre is within clearance + half the diagonal.
  const double reach = c + 0.5 * std::sqrt(3.0) * 0.2;
  for (int k = 0; k < g.dims()[2]; k += 3)
    for (int j = 0; j < g.dims()[1]; j += 2)
      for (int i = 0; i < g.dims()[0]; i += 2)
        ASSERT_EQ(g.blocked(i, j, k), clearance_of(m, g.center(i, j, k)) < reach)
            << i << " " << j << " " << k;
}

TEST(PathSearch, StraightLineInOpenSpace) {
  ObstacleMap m;
  m.lo = Vec3(0, 0, 0), m.hi = Vec3(10, 10, 4);
  const OccupancyGrid g(m, 0.2, 0.5);
  const Vec3 a(1, 1, 2), b(9, 7, 2.5);
  const GridPath p = find_path(g, a, b);
  EXPECT_EQ(p.points.front(), a);
  EXPECT_EQ(p.points.back(), b);
  const auto s = shorten_path(g, p.points);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(polyline_length(s), (b - a).norm(), 1e-12);
  // The grid path is at most the octile overhead longer than the straight line.
  EXPECT_LE(p.length, 1.09 * (b - a).norm() + 0.4);
}

TEST(PathSearch, GoesThroughTheHoleInTheWall) {
  const ObstacleMap m = wall_map(true);
  const double c = 0.5;
  const OccupancyGrid g(m, 0.1, c);
  const Vec3 a(1.5, 1.5, 2.0), b(8.5, 6.5, 2.0);
  const GridPath p = find_path(g, a, b);
  const auto s = shorten_path(g, p.points);
  bool through = false;
  for (const Vec3& q : along(s)) {
    ASSERT_GE(clearance_of(m, q), c - 1e-9) << q.transpose();
    if (q.x() > 4.0 && q.x() < 5.0) {
      through = true;
      EXPECT_GT(q.y(), 3.0 + c - 1e-9);
      EXPECT_LT(q.y(), 5.0 - c + 1e-9);
      EXPECT_GT(q.z(), 1.0 + c - 1e-9);
      EXPECT_LT(q.z(), 3.0 - c + 1e-9);
    }
  }
  EXPECT_TRUE(through);
  for (std::size_t i = 0; i + 1 < s.size(); ++i) EXPECT_TRUE(g.segment_free(s[i], s[i + 1]));
  EXPECT_LE(s.size(), 5u);  // a handful of segments, not hundreds of cells
  EXPECT_LE(polyline_length(s), p.length + 1e-9);
}

TEST(PathSearch, ReportsWhenThereIsNoPath) {
  const OccupancyGrid g(wall_map(false), 0.2, 0.3);
  try {
    find_path(g, Vec3(1.5, 1.5, 2.0), Vec3(8.5, 6.5, 2.0));
    ADD_FAILURE() << "found a path through a closed wall";
  } catch (const PathNotFound& e) {
    EXPECT_NE(std::string(e.what()).find("no path"), std::string::npos) << e.what();
  }
  // A hole narrower than twice the clearance is closed too.
  const OccupancyGrid narrow(wall_map(true), 0.2, 1.05);
  EXPECT_THROW(find_path(narrow, Vec3(1.5, 1.5, 2.0), Vec3(8.5, 6.5, 2.0)), PathNotFound);
}

TEST(PathSearch, BlockedOrOutsideEndsAreNamed) {
  const OccupancyGrid g(wall_map(true), 0.2, 0.3);
  auto message = [&](const Vec3& a, const Vec3& b) {
    try {
      find_path(g, a, b);
    } catch (const PathNotFound& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(Vec3(4.5, 1, 2), Vec3(8, 6, 2)).find("the start"), std::string::npos);
  EXPECT_NE(message(Vec3(1, 1, 2), Vec3(8, 6, 0.1)).find("the goal"), std::string::npos);
  EXPECT_NE(message(Vec3(-1, 1, 2), Vec3(8, 6, 2)).find("outside the map"), std::string::npos);
}

// Dijkstra on the same graph (26 neighbours, a diagonal move needs its whole box free),
// written independently: A*'s cost must match within its tie-break factor.
double dijkstra_cells(const OccupancyGrid& g, std::array<int, 3> s, std::array<int, 3> t) {
  std::vector<double> dist(g.storage_size(), 1e300);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  dist[g.index(s[0], s[1], s[2])] = 0.0;
  q.push({0.0, g.index(s[0], s[1], s[2])});
  while (!q.empty()) {
    auto [du, u] = q.top();
    q.pop();
    if (du > dist[u]) continue;
    const auto [i, j, k] = g.cell_at(u);
    if (std::array<int, 3>{i, j, k} == t) return du;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          bool ok = true;
          for (int a = std::min(0, dx); a <= std::max(0, dx); ++a)
            for (int b = std::min(0, dy); b <= std::max(0, dy); ++b)
              for (int c = std::min(0, dz); c <= std::max(0, dz); ++c)
                ok = ok && !g.blocked(i + a, j + b, k + c);
          if (!ok) continue;
          const std::size_t v = g.index(i + dx, j + dy, k + dz);
          const double nd = du + std::sqrt(double(dx * dx + dy * dy + dz * dz));
          if (nd < dist[v]) dist[v] = nd, q.push({nd, v});
        }
  }
  return 1e300;
}

TEST(IndexedHeap, PopsInTheOrderOfFThenIndexWithKeysLowered) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 100.0f);
  const std::uint32_t cells = 2000;
  std::vector<std::uint32_t> slots(cells);
  IndexedHeap heap(slots.data());
  std::vector<float> f(cells, -1.0f);  // -1: not pushed
  std::vector<bool> popped(cells, false);
  for (int round = 0; round < 20000; ++round) {
    const std::uint32_t c = rng() % cells;
    if (popped[c]) continue;
    const float v = std::floor(u(rng));  // integers: many equal keys, ordered by cell
    if (f[c] < 0.0f) {
      heap.push(v, c), f[c] = v;
    } else if (v < f[c]) {
      heap.decrease(v, c), f[c] = v;
    }
    if (round % 3 == 0 && !heap.empty()) {
      // The expected minimum, by brute force over the cells in the heap.
      std::uint32_t best = cells;
      for (std::uint32_t k = 0; k < cells; ++k)
        if (f[k] >= 0.0f && !popped[k] && (best == cells || f[k] < f[best])) best = k;
      ASSERT_EQ(heap.pop(), best) << "round " << round;
      popped[best] = true;
    }
  }
}

TEST(PathSearch, PullTautShortensAndKeepsEveryPointFree) {
  const ObstacleMap m = wall_map(true);
  const OccupancyGrid g(m, 0.1, 0.5);
  const Vec3 a(1.5, 1.5, 2.0), b(8.5, 6.5, 2.0);
  const GridPath p = find_path(g, a, b);
  // Greedy shortening alone: from each kept point the farthest one in sight.
  std::vector<Vec3> greedy{p.points.front()};
  for (std::size_t anchor = 0; anchor + 1 < p.points.size();) {
    std::size_t best = anchor + 1;
    for (std::size_t k = p.points.size() - 1; k > anchor + 1; --k)
      if (g.segment_free(p.points[anchor], p.points[k])) {
        best = k;
        break;
      }
    greedy.push_back(p.points[best]);
    anchor = best;
  }
  std::vector<Vec3> taut = greedy;
  pull_taut(g, taut);
  EXPECT_EQ(taut.front(), a);
  EXPECT_EQ(taut.back(), b);
  EXPECT_LT(polyline_length(taut), polyline_length(greedy) - 1e-3);
  EXPECT_EQ(shorten_path(g, p.points), taut);
  for (const Vec3& q : along(taut)) ASSERT_GE(clearance_of(m, q), 0.5 - 1e-9) << q.transpose();
}

TEST(PathSearch, AsShortAsDijkstraUpToTheTieBreak) {
  RandomMapOptions o;
  o.size = Vec3(8, 8, 3);
  o.cylinders = 14, o.rings = 2, o.free_radius = 1.0, o.corner_margin = 1.0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    o.seed = seed;
    const ObstacleMap m = random_map(o);
    const OccupancyGrid g(m, 0.2, 0.3);
    const GridPath p = find_path(g, *m.start, *m.goal);
    // Cell-centre length: drop the exact ends, which replace the first and last centres.
    double cells = 0.0;
    std::vector<Vec3> centres = p.points;
    const auto s = g.cell_of(*m.start), t = g.cell_of(*m.goal);
    centres.front() = g.center(s[0], s[1], s[2]);
    centres.back() = g.center(t[0], t[1], t[2]);
    cells = polyline_length(centres) / g.resolution();
    const double best = dijkstra_cells(g, s, t);
    EXPECT_GE(cells, best - 1e-6) << "seed " << seed;
    EXPECT_LE(cells, best * (1.0 + PathSearchOptions{}.tie_break) + 1e-6) << "seed " << seed;
    // Weighted: within its factor, and no more cells expanded.
    PathSearchOptions weighted;
    weighted.weight = 1.5;
    const GridPath pw = find_path(g, *m.start, *m.goal, weighted);
    EXPECT_LE(pw.length, 1.5 * (1.0 + weighted.tie_break) * p.length + 2 * g.resolution());
    EXPECT_LE(pw.expanded, p.expanded) << "seed " << seed;
    // Every move is between neighbouring free cells.
    for (std::size_t i = 1; i + 1 < centres.size(); ++i) {
      EXPECT_LE((centres[i] - centres[i - 1]).norm(), std::sqrt(3.0) * 0.2 + 1e-9);
      EXPECT_TRUE(g.point_free(centres[i]));
    }
  }
}

}  // namespace
}  // namespace omnitraj
