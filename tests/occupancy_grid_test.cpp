// The occupancy grid's rasteriser takes shortcuts (a cylinder's or a box's column settled at
// its two ends, a torus's cells settled without distance() away from its surface, solids as
// tall as the grid without an estimate): the grid must still be the one that testing every
// cell gives, exactly. Checked cell by cell against that test on maps that exercise each
// shortcut: full-height and short cylinders, tori at every tilt with holes wider and narrower
// than the reach, boxes, two resolutions and three clearances; and one map far from the
// origin, where rounding is larger.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "frontend/large_buffer.hpp"
#include "frontend/occupancy_grid.hpp"
#include "frontend/random_map.hpp"

namespace omnitraj {
namespace {

// The grid's rule, cell by cell: blocked when the centre lies less than `reach` inside a face
// of the bounds along some axis, or within `reach` of a solid (distance() <= reach).
bool blocked_by_rule(const ObstacleMap& m, const OccupancyGrid& g, int i, int j, int k,
                     double reach) {
  const Vec3 c = g.center(i, j, k);
  for (int a = 0; a < 3; ++a)
    if (!(std::min(c[a] - m.lo[a], m.hi[a] - c[a]) >= reach)) return true;
  for (const Cylinder& o : m.cylinders)
    if (distance(o, c) <= reach) return true;
  for (const Ring& o : m.rings)
    if (distance(o, c) <= reach) return true;
  for (const Box& o : m.boxes)
    if (distance(o, c) <= reach) return true;
  return false;
}

ObstacleMap test_map(std::uint64_t seed) {
  RandomMapOptions o;
  o.size = Vec3(9, 8, 3);
  o.cylinders = 12, o.rings = 6, o.seed = seed;
  o.ring_radius_min = 0.2, o.ring_radius_max = 1.3;  // holes narrower and wider than the reach
  o.ring_max_tilt = 1.5;                             // axes from horizontal to near vertical
  o.corner_margin = 1.0, o.free_radius = 1.0;
  ObstacleMap m = random_map(o);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 5; ++n) {  // cylinders that stop short of the floor or the ceiling
    Cylinder c;
    c.center = Eigen::Vector2d(9 * u(rng), 8 * u(rng));
    c.radius = 0.05 + 0.4 * u(rng);
    c.z0 = 1.5 * u(rng);
    c.z1 = c.z0 + 0.2 + 1.5 * u(rng);
    m.cylinders.push_back(c);
  }
  m.rings.push_back({Vec3(4.5, 4, 1.5), Vec3::UnitZ(), 0.8, 0.1});  // axis exactly vertical
  m.rings.push_back({Vec3(2, 5, 1.2), Vec3::UnitX(), 0.5, 0.05});   // and exactly horizontal
  for (int n = 0; n < 4; ++n) {
    Box b;
    b.min = Vec3(8 * u(rng), 7 * u(rng), 2 * u(rng));
    b.max = b.min + Vec3(0.1 + u(rng), 0.1 + u(rng), 0.1 + u(rng));
    m.boxes.push_back(b);
  }
  return m;
}

// The same map far from the origin (as in UTM coordinates), where rounding is larger.
ObstacleMap shifted(ObstacleMap m, const Vec3& by) {
  m.lo += by, m.hi += by;
  for (Cylinder& c : m.cylinders) c.center += by.head<2>(), c.z0 += by.z(), c.z1 += by.z();
  for (Ring& r : m.rings) r.center += by;
  for (Box& b : m.boxes) b.min += by, b.max += by;
  return m;
}

TEST(OccupancyGrid, EqualsTestingEveryCell) {
  for (std::uint64_t seed : {1, 2, 3, 4})
    for (double h : {0.1, 0.23})
      for (double clearance : {0.0, 0.3, 0.6}) {
        const ObstacleMap m = seed < 4 ? test_map(seed) : shifted(test_map(1), Vec3(4.3e5, 5.2e6, 120));
        const OccupancyGrid g(m, h, clearance);
        const double reach = clearance + 0.5 * std::sqrt(3.0) * h;  // as the grid computes it
        int blocked = 0, differ = 0;
        for (int k = 0; k < g.dims()[2]; ++k)
          for (int j = 0; j < g.dims()[1]; ++j)
            for (int i = 0; i < g.dims()[0]; ++i) {
              const bool rule = blocked_by_rule(m, g, i, j, k, reach);
              blocked += rule;
              if (g.blocked(i, j, k) != rule && ++differ <= 5)
                ADD_FAILURE() << "seed " << seed << ", h " << h << ", clearance " << clearance
                              << ": cell " << i << " " << j << " " << k << " is "
                              << (rule ? "blocked" : "free") << " by the rule";
            }
        EXPECT_EQ(differ, 0);
        EXPECT_EQ(static_cast<std::size_t>(blocked), g.blocked_count());
        EXPECT_GT(blocked, 0);
        EXPECT_LT(static_cast<std::size_t>(blocked), g.cell_count());
      }
}

// The grid's storage: from 1 MiB on whole 2 MiB blocks (aligned to them), below that plain
// malloc; either way a working allocator for std::vector (copies, growth, contents).
TEST(HugePageAllocator, LargeAndSmallVectorsWork) {
  using Bytes = std::vector<std::uint8_t, HugePageAllocator<std::uint8_t>>;
  Bytes large(3u << 20, 7);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large.data()) % (std::uintptr_t{2} << 20), 0u);
  large.back() = 9;
  Bytes copy = large;
  EXPECT_EQ(copy, large);
  Bytes small(100, 1);
  small.resize(5000, 2);  // grows past the first block
  EXPECT_EQ(small[99], 1);
  EXPECT_EQ(small[4999], 2);
  std::vector<double, HugePageAllocator<double>> wide(1u << 18, 0.5);  // 2 MiB of doubles
  EXPECT_EQ(wide[12345], 0.5);
  EXPECT_THROW((void)HugePageAllocator<double>().allocate(std::size_t(-1) / 4), std::bad_alloc);
}

// A huge-page block given back is kept for the thread's next block of its size (the next grid
// of a map of the same size), and only for that size.
TEST(HugePageAllocator, TheLastBlockIsReusedForTheSameSize) {
  using Bytes = std::vector<std::uint8_t, HugePageAllocator<std::uint8_t>>;
  const std::uint8_t* first = nullptr;
  {
    Bytes grid(3u << 20, 1);
    first = grid.data();
  }
  Bytes other(5u << 20, 2);  // another size: a block of its own
  EXPECT_NE(other.data(), first);
  Bytes again(3u << 20, 3);  // still cached: `other` took none
  EXPECT_EQ(again.data(), first);
  EXPECT_EQ(again.front(), 3);
  EXPECT_EQ(again.back(), 3);
  Bytes next(3u << 20, 4);  // the cache is empty now
  EXPECT_NE(next.data(), first);
}

// A grid above 1 MiB (on the huge-page path) against the rule, on a sparse map so that the
// cell-by-cell test stays quick.
TEST(OccupancyGrid, LargeGridEqualsTestingEveryCell) {
  ObstacleMap m;
  m.lo = Vec3(0, 0, 0), m.hi = Vec3(14, 12, 2);
  Cylinder c;
  c.center = Eigen::Vector2d(4, 5), c.radius = 0.3, c.z0 = 0, c.z1 = 2;
  m.cylinders.push_back(c);
  m.rings.push_back({Vec3(9, 6, 1), Vec3(0.6, 0.8, 0), 0.7, 0.08});
  m.boxes.push_back({Vec3(11, 2, 0.5), Vec3(12, 3, 1.2)});
  const OccupancyGrid g(m, 0.05, 0.2);  // 280 x 240 x 40 cells
  ASSERT_GT(g.storage_size(), std::size_t{1} << 20);
  const double reach = 0.2 + 0.5 * std::sqrt(3.0) * 0.05;
  int differ = 0;
  for (int k = 0; k < g.dims()[2]; ++k)
    for (int j = 0; j < g.dims()[1]; ++j)
      for (int i = 0; i < g.dims()[0]; ++i)
        differ += g.blocked(i, j, k) != blocked_by_rule(m, g, i, j, k, reach);
  EXPECT_EQ(differ, 0);
}

// segment_free walks the cells a segment crosses (a 3-D DDA on storage indices). The oracle
// here finds them another way: every parameter t where the segment crosses a cell face, sorted;
// the midpoint of each interval between two crossings lies in one of its cells. The segment is
// free exactly when all of those cells are inside the grid and free (random segments meet no
// edge or corner exactly). Some segments end outside the map.
TEST(OccupancyGrid, SegmentFreeCrossesExactlyTheCellsOnTheSegment) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int free_count = 0, blocked_count = 0;
  for (std::uint64_t seed : {1, 2, 3})
    for (double h : {0.1, 0.23}) {
      const ObstacleMap m = test_map(seed);
      const OccupancyGrid g(m, h, 0.3);
      const Vec3 lo = g.origin();
      const Vec3 span = h * Vec3(g.dims()[0], g.dims()[1], g.dims()[2]);
      for (int n = 0; n < 3000; ++n) {
        const Vec3 a = lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(span * 1.1) - 0.05 * span;
        const Vec3 b = a + (n % 2 ? 0.5 : 4.0) * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
        std::vector<double> ts{0.0, 1.0};
        for (int k = 0; k < 3; ++k) {
          const double d = b[k] - a[k];
          if (d == 0.0) continue;
          const double c0 = (std::min(a[k], b[k]) - lo[k]) / h, c1 = (std::max(a[k], b[k]) - lo[k]) / h;
          for (double f = std::ceil(c0); f <= c1; f += 1.0) {
            const double t = (lo[k] + f * h - a[k]) / d;
            if (t > 0.0 && t < 1.0) ts.push_back(t);
          }
        }
        std::sort(ts.begin(), ts.end());
        bool expect_free = true;
        for (std::size_t i = 0; i + 1 < ts.size() && expect_free; ++i) {
          const auto c = g.cell_of(a + 0.5 * (ts[i] + ts[i + 1]) * (b - a));
          expect_free = !g.blocked(c[0], c[1], c[2]);
        }
        ASSERT_EQ(g.segment_free(a, b), expect_free)
            << "map " << seed << ", h " << h << ", from " << a.transpose() << " to " << b.transpose();
        (expect_free ? free_count : blocked_count) += 1;
      }
    }
  EXPECT_GT(free_count, 1000);  // both answers are exercised
  EXPECT_GT(blocked_count, 3000);
}

}  // namespace
}  // namespace omnitraj
