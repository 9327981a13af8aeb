// Path search: the inflated grid keeps its promise (every point of a free cell has the
// clearance), A* finds the way around and through a wall, is as short as an independent
// Dijkstra on the same graph (up to its tie-break), says clearly when there is no way, and the
// shortened path keeps the clearance everywhere along its segments. Jump point search finds
// paths of exactly A*'s optimal cost, fails where A* fails, and moves only by legal steps, on
// many random grids.
#include <cmath>
#include <cstdio>
#include <functional>
#include <queue>
#include <random>
#include <tuple>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "frontend/indexed_heap.hpp"
#include "frontend/occupancy_grid.hpp"
#include "frontend/path_search.hpp"
#include "frontend/radix_heap.hpp"
#include "frontend/random_map.hpp"
#include "support/grid_dijkstra.hpp"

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

// Dijkstra on the same graph (tests/support/grid_dijkstra.hpp), written independently: A*'s
// cost must match within its tie-break factor.
double dijkstra_cells(const OccupancyGrid& g, std::array<int, 3> s, std::array<int, 3> t) {
  const double d =
      testing::grid_distances(g, g.index(s[0], s[1], s[2]))[g.index(t[0], t[1], t[2])];
  return std::isfinite(d) ? d : 1e300;
}

// The jump point search's open list pops in the order of one heap of all its entries: f, then
// h, then id. Keys are pushed mostly as A* pushes them (never below the last f popped but by
// rounding), with many equal f (and equal f and h), f spread over a few cells and sometimes far
// above (some beyond the quantised keys' range), across refills of the lowest bucket; and some
// well below the last f, which the heap must order too.
TEST(RadixHeap, PopsInTheOrderOfOneHeapOfAllEntries) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int run = 0; run < 20; ++run) {
    RadixHeap heap;
    std::priority_queue<RadixHeap::Entry, std::vector<RadixHeap::Entry>,
                        std::function<bool(const RadixHeap::Entry&, const RadixHeap::Entry&)>>
        reference([](const RadixHeap::Entry& a, const RadixHeap::Entry& b) {
          return std::tie(b.f, b.h, b.id) < std::tie(a.f, a.h, a.id);  // not Entry's own <
        });
    const double f0 = 300.0 * u(rng);
    heap.reset(f0);
    double last = f0;
    std::uint32_t id = 0;
    int pops = 0;
    for (int step = 0; step < 20000; ++step) {
      if (u(rng) < 0.55 || reference.empty()) {
        double f;
        const double r = u(rng);
        if (r < 0.2) f = last;                                      // a tie with the last
        else if (r < 0.24) f = last - 1e-13 * u(rng);                // below it by rounding
        else if (r < 0.25) f = std::max(0.0, last - 3 * u(rng));     // well below it
        else if (r < 0.95) f = last + std::floor(64 * u(rng)) / 32;  // near, many equal
        else if (r < 0.99) f = last + 1000 * u(rng);                 // far above
        else f = last + 1e17 * u(rng);  // beyond the keys' range: they share the last key
        const RadixHeap::Entry e{f, static_cast<float>(std::floor(4 * u(rng))), id++};
        heap.push(e);
        reference.push(e);
      } else {
        ASSERT_FALSE(heap.empty());
        const RadixHeap::Entry* next = heap.peek();
        const RadixHeap::Entry want = reference.top();
        reference.pop();
        if (next) ASSERT_EQ(next->id, want.id) << "run " << run << ", step " << step;
        const RadixHeap::Entry got = heap.pop();
        ASSERT_EQ(got.id, want.id) << "run " << run << ", step " << step;
        ASSERT_EQ(got.f, want.f);
        last = got.f;
        ++pops;
      }
      ASSERT_EQ(heap.empty(), reference.empty());
    }
    EXPECT_GT(pops, 8000);
  }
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
    const auto s = g.cell_of(*m.start), t = g.cell_of(*m.goal);
    const double best = dijkstra_cells(g, s, t);
    PathSearchOptions astar;
    astar.algorithm = PathAlgorithm::a_star;
    const GridPath pa = find_path(g, *m.start, *m.goal, astar);
    const GridPath p = find_path(g, *m.start, *m.goal);  // the default: jump point search
    for (const GridPath* path : {&pa, &p}) {
      // Cell-centre length: drop the exact ends, which replace the first and last centres.
      std::vector<Vec3> centres = path->points;
      centres.front() = g.center(s[0], s[1], s[2]);
      centres.back() = g.center(t[0], t[1], t[2]);
      const double cells = polyline_length(centres) / g.resolution();
      EXPECT_GE(cells, best - 1e-6) << "seed " << seed;
      // A* within its tie-break, jump point search exactly.
      const double slack = path == &pa ? astar.tie_break : 0.0;
      EXPECT_LE(cells, best * (1.0 + slack) + 1e-6) << "seed " << seed;
      // Every move is between neighbouring free cells.
      for (std::size_t i = 1; i + 1 < centres.size(); ++i) {
        EXPECT_LE((centres[i] - centres[i - 1]).norm(), std::sqrt(3.0) * 0.2 + 1e-9);
        EXPECT_TRUE(g.point_free(centres[i]));
      }
    }
    // Weighted A*: within its factor, and no more cells expanded than A*.
    PathSearchOptions weighted = astar;
    weighted.weight = 1.5;
    const GridPath pw = find_path(g, *m.start, *m.goal, weighted);
    EXPECT_LE(pw.length, 1.5 * (1.0 + weighted.tie_break) * pa.length + 2 * g.resolution());
    EXPECT_LE(pw.expanded, pa.expanded) << "seed " << seed;
  }
}

// The fact jump point search prunes by (frontend/jump_point_search.cpp): for a move d into a
// cell and a move m out of it that is not a sub-move of d (it changes a component d keeps),
// the route from d's start to m's end that takes sign(d + m) first and then the rest is never
// longer than d then m; when it is as long, it is m then d, with m the bigger move. Checked
// here for all 26 x 26 pairs, independently of the search's own tables.
TEST(JumpPointSearch, ThePreferredRouteIsNeverLonger) {
  std::vector<std::array<int, 3>> moves;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) moves.push_back({dx, dy, dz});
  auto len = [](const std::array<int, 3>& a) {
    return std::sqrt(double(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]));
  };
  int pairs = 0, ties = 0;
  for (const auto& d : moves)
    for (const auto& m : moves) {
      bool sub = true;
      for (int i = 0; i < 3; ++i) sub = sub && (m[i] == 0 || m[i] == d[i]);
      if (sub) continue;
      std::array<int, 3> a{}, b{};
      for (int i = 0; i < 3; ++i) {
        const int D = d[i] + m[i];
        a[i] = (D > 0) - (D < 0);
        b[i] = D - a[i];
      }
      if (a == std::array<int, 3>{0, 0, 0}) continue;  // m goes back
      ++pairs;
      const double route = len(a) + (b == std::array<int, 3>{0, 0, 0} ? 0.0 : len(b));
      const double two = len(d) + len(m);
      ASSERT_LE(route, two + 1e-12);
      if (route > two - 1e-12) {
        ++ties;
        EXPECT_EQ(a, m);
        EXPECT_EQ(b, d);
        EXPECT_GT(len(m), len(d));
      }
    }
  // 26 x 26, less the sub-moves (8 x 7 + 12 x 3 + 6 x 1) and the 26 reversals.
  EXPECT_EQ(pairs, 552);
  EXPECT_EQ(ties, 72);
}

// A grid of cells of 1 m with clearance 0: a box between the centres of two cells blocks
// exactly the cells of that range (the next centres are 1 m > sqrt(3)/2 m away), and the
// outer layer is blocked by the bounds, so `n` free cells per axis at most.
struct CellMap {
  ObstacleMap map;
  explicit CellMap(const std::array<int, 3>& n) {
    map.lo = Vec3::Zero();
    map.hi = Vec3(n[0] + 2, n[1] + 2, n[2] + 2);
  }
  // Blocks cells lo..hi (inclusive, map cell numbers).
  void block(const std::array<int, 3>& lo, const std::array<int, 3>& hi) {
    map.boxes.push_back({Vec3(lo[0] + 0.49, lo[1] + 0.49, lo[2] + 0.49),
                         Vec3(hi[0] + 0.51, hi[1] + 0.51, hi[2] + 0.51)});
  }
};

// A random grid: single cells blocked with probability `density`, some random boxes, and
// sometimes walls across the whole map with a few (or no) holes.
OccupancyGrid random_cell_grid(std::mt19937& rng, const std::array<int, 3>& n, double density) {
  CellMap cm(n);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto pick = [&](int hi) { return static_cast<int>(rng() % static_cast<unsigned>(hi)); };
  for (int k = 1; k <= n[2]; ++k)
    for (int j = 1; j <= n[1]; ++j)
      for (int i = 1; i <= n[0]; ++i)
        if (u(rng) < density) cm.block({i, j, k}, {i, j, k});
  const int boxes = pick(8);
  for (int b = 0; b < boxes; ++b) {
    std::array<int, 3> lo{}, hi{};
    for (int a = 0; a < 3; ++a) {
      lo[a] = 1 + pick(n[a]);
      hi[a] = std::min(n[a], lo[a] + pick(std::max(1, n[a] / 2)));
    }
    cm.block(lo, hi);
  }
  if (u(rng) < 0.5) {  // a wall across axis `a` at cell w, with 0..2 square holes
    const int a = pick(3), w = 1 + pick(n[a]);
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const int holes = pick(3);
    std::vector<std::array<int, 4>> hole;  // b0, b1, c0, c1
    for (int h = 0; h < holes; ++h) {
      const int b0 = 1 + pick(n[b]), c0 = 1 + pick(n[c]);
      hole.push_back({b0, std::min(n[b], b0 + pick(3)), c0, std::min(n[c], c0 + pick(3))});
    }
    for (int j = 1; j <= n[b]; ++j)
      for (int k = 1; k <= n[c]; ++k) {
        bool open = false;
        for (const auto& h : hole)
          open = open || (j >= h[0] && j <= h[1] && k >= h[2] && k <= h[3]);
        if (open) continue;
        std::array<int, 3> cell{};
        cell[a] = w, cell[b] = j, cell[c] = k;
        cm.block(cell, cell);
      }
  }
  return OccupancyGrid(cm.map, 1.0, 0.0);
}

// The cost of a grid path in cells: through the centres of its cells (its exact end points
// replaced by the centres of their cells).
double cells_cost(const OccupancyGrid& g, std::vector<Vec3> points) {
  for (Vec3* p : {&points.front(), &points.back()}) {
    const auto c = g.cell_of(*p);
    *p = g.center(c[0], c[1], c[2]);
  }
  return polyline_length(points) / g.resolution();
}

// Every step of `points` (cell centres) is a legal move: to one of the 26 neighbours, with
// every cell of the box it spans free. (Start = goal gives the point twice.)
void expect_legal_steps(const OccupancyGrid& g, const std::vector<Vec3>& points,
                        const std::string& what) {
  if (points.size() == 2 && points[0] == points[1]) return;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto c = g.cell_of(points[i]);
    ASSERT_FALSE(g.blocked(c[0], c[1], c[2])) << what << " point " << i;
    if (i == 0) continue;
    const auto p = g.cell_of(points[i - 1]);
    int d[3];
    for (int a = 0; a < 3; ++a) {
      d[a] = c[a] - p[a];
      ASSERT_LE(std::abs(d[a]), 1) << what << " step " << i;
    }
    ASSERT_TRUE(d[0] || d[1] || d[2]) << what << " step " << i << " stays";
    for (int a = std::min(0, d[0]); a <= std::max(0, d[0]); ++a)
      for (int b = std::min(0, d[1]); b <= std::max(0, d[1]); ++b)
        for (int cc = std::min(0, d[2]); cc <= std::max(0, d[2]); ++cc)
          ASSERT_FALSE(g.blocked(p[0] + a, p[1] + b, p[2] + cc))
              << what << " step " << i << " cuts a corner";
  }
}

TEST(JumpPointSearch, SameCostAsAStarOnRandomGrids) {
  std::mt19937 rng(20261217);
  PathSearchOptions astar, jps;
  astar.algorithm = PathAlgorithm::a_star;
  jps.algorithm = PathAlgorithm::jump_point;
  astar.tie_break = 0.0;  // A* is exact then; jump point search always is
  const PathSearchOptions defaults;  // jump point search, tie_break 1e-3 (not used by it)
  int found = 0, unreachable = 0, checked_by_dijkstra = 0;
  std::size_t expanded_astar = 0, expanded_jps = 0;
  const double densities[] = {0.0, 0.03, 0.1, 0.2, 0.3, 0.4, 0.5};
  for (int round = 0; round < 10; ++round)
    for (const double density : densities) {
      std::array<int, 3> n{};
      for (int a = 0; a < 3; ++a) n[a] = 6 + static_cast<int>(rng() % 35);  // 6..40
      if (round % 3 == 2) {  // long and thin: runs over more than one 64-cell word of bits
        for (int a = 0; a < 3; ++a) n[a] = 4 + static_cast<int>(rng() % 9);
        n[rng() % 3] = 65 + static_cast<int>(rng() % 90);
      }
      const OccupancyGrid g = random_cell_grid(rng, n, density);
      std::vector<std::array<int, 3>> free_cells;
      for (int k = 0; k < g.dims()[2]; ++k)
        for (int j = 0; j < g.dims()[1]; ++j)
          for (int i = 0; i < g.dims()[0]; ++i)
            if (!g.blocked(i, j, k)) free_cells.push_back({i, j, k});
      if (free_cells.size() < 2) continue;
      for (int q = 0; q < 4; ++q) {
        const auto s = free_cells[rng() % free_cells.size()];
        const auto t = free_cells[rng() % free_cells.size()];
        const Vec3 a = g.center(s[0], s[1], s[2]), b = g.center(t[0], t[1], t[2]);
        const std::string what = fmt::format("round {} density {} dims {}x{}x{} query {}", round,
                                             density, n[0], n[1], n[2], q);
        GridPath pa, pj;
        bool a_found = true, j_found = true;
        try {
          pa = find_path(g, a, b, astar);
        } catch (const PathNotFound&) {
          a_found = false;
        }
        try {
          pj = find_path(g, a, b, jps);
        } catch (const PathNotFound& e) {
          j_found = false;
          EXPECT_NE(std::string(e.what()).find("no path"), std::string::npos) << e.what();
        }
        ASSERT_EQ(a_found, j_found) << what;
        if (!a_found) {
          ++unreachable;
          continue;
        }
        ++found;
        expanded_astar += pa.expanded;
        expanded_jps += pj.expanded;
        expect_legal_steps(g, pj.points, what);
        EXPECT_EQ(pj.points.front(), a) << what;
        EXPECT_EQ(pj.points.back(), b) << what;
        const double ca = cells_cost(g, pa.points), cj = cells_cost(g, pj.points);
        EXPECT_NEAR(cj, ca, 1e-9 * std::max(1.0, ca)) << what;
        if (q == 0) {  // and against the independent Dijkstra
          ++checked_by_dijkstra;
          EXPECT_NEAR(cj, dijkstra_cells(g, s, t), 1e-9 * std::max(1.0, ca)) << what;
        }
        // The default options: just as short.
        const GridPath pd = find_path(g, a, b, defaults);
        EXPECT_NEAR(cells_cost(g, pd.points), ca, 1e-9 * std::max(1.0, ca)) << what;
      }
    }
  std::printf("[ info ] %d paths of equal cost (%d also against Dijkstra), %d unreachable; "
              "expanded: A* %zu, JPS %zu\n",
              found, checked_by_dijkstra, unreachable, expanded_astar, expanded_jps);
  EXPECT_GT(found, 150);
  EXPECT_GT(unreachable, 20);
}

// The paper's kind of map (cylinders and rings, 0.1 m cells: rows of 160 cells), as A*.
TEST(JumpPointSearch, SameCostAsAStarOnRandomMaps) {
  PathSearchOptions astar, jps;
  astar.algorithm = PathAlgorithm::a_star;
  jps.algorithm = PathAlgorithm::jump_point;
  astar.tie_break = 0.0;
  RandomMapOptions o;
  o.size = Vec3(16, 16, 4);
  o.cylinders = 40, o.rings = 6, o.free_radius = 1.0, o.corner_margin = 1.0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    o.seed = seed;
    const ObstacleMap m = random_map(o);
    const OccupancyGrid g(m, 0.1, 0.3);
    const GridPath pa = find_path(g, *m.start, *m.goal, astar);
    const GridPath pj = find_path(g, *m.start, *m.goal, jps);
    const double ca = cells_cost(g, pa.points), cj = cells_cost(g, pj.points);
    EXPECT_NEAR(cj, ca, 1e-9 * ca) << "seed " << seed;
    expect_legal_steps(g, pj.points, fmt::format("seed {}", seed));
    EXPECT_LT(pj.expanded * 3, pa.expanded) << "seed " << seed;
    // Start and goal swapped, and to a point in the middle.
    const GridPath back = find_path(g, *m.goal, *m.start, jps);
    EXPECT_NEAR(cells_cost(g, back.points), ca, 1e-9 * ca) << "seed " << seed;
    for (const Vec3& mid : {Vec3(8.05, 7.95, 2.0), Vec3(3.0, 12.0, 1.0)}) {
      if (!g.point_free(mid)) continue;
      const double a = cells_cost(g, find_path(g, *m.start, mid, astar).points);
      const GridPath j = find_path(g, *m.start, mid, jps);
      EXPECT_NEAR(cells_cost(g, j.points), a, 1e-9 * a) << "seed " << seed;
      expect_legal_steps(g, j.points, "to the middle");
    }
  }
}

TEST(JumpPointSearch, OnTheWallMapsAsAStar) {
  PathSearchOptions astar, jps;
  astar.algorithm = PathAlgorithm::a_star;
  jps.algorithm = PathAlgorithm::jump_point;
  astar.tie_break = 0.0;
  const OccupancyGrid open(wall_map(true), 0.1, 0.5);
  const Vec3 a(1.5, 1.5, 2.0), b(8.5, 6.5, 2.0);
  const GridPath pa = find_path(open, a, b, astar), pj = find_path(open, a, b, jps);
  EXPECT_NEAR(cells_cost(open, pj.points), cells_cost(open, pa.points), 1e-9 * pa.length);
  EXPECT_LT(pj.expanded * 20, pa.expanded);
  expect_legal_steps(open, pj.points, "wall with a hole");
  const OccupancyGrid closed(wall_map(false), 0.2, 0.3);
  EXPECT_THROW(find_path(closed, a, b, jps), PathNotFound);
  // Start = goal, and start next to goal.
  EXPECT_EQ(find_path(open, a, a, jps).points, (std::vector<Vec3>{a, a}));
  const GridPath step = find_path(open, a, a + Vec3(0.1, 0.1, 0.0), jps);
  EXPECT_EQ(step.points.size(), 2u);
  // Weighted A* stays A*'s.
  PathSearchOptions weighted = jps;
  weighted.weight = 1.5;
  EXPECT_THROW(find_path(open, a, b, weighted), std::invalid_argument);
}

}  // namespace
}  // namespace omnitraj
