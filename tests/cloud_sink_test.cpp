// A cloud past the point limit, reduced to the corners of the cells it fills: the map made
// from the reduced cloud occupies every voxel the full cloud occupies (at any alignment of the
// map's bounds), and not many more; below the limit nothing changes; without a voxel the limit
// refuses.
#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "frontend/cloud_sink.hpp"
#include "frontend/point_cloud.hpp"

namespace omnitraj {
namespace {

// The voxels map_from_points occupies, as their boxes' centres' indices.
std::set<std::tuple<long, long, long>> occupied(const std::vector<Vec3>& points,
                                                const Vec3& lo, const Vec3& hi, double voxel) {
  CloudMapOptions o;
  o.voxel = voxel, o.lo = lo, o.hi = hi;
  const ObstacleMap m = map_from_points(points, o);
  std::set<std::tuple<long, long, long>> out;
  for (const Box& b : m.boxes) {
    const Vec3 a = (b.min - lo) / voxel, c = (b.max - lo) / voxel;
    for (long k = std::lround(a.z()); k < std::lround(c.z()); ++k)
      for (long j = std::lround(a.y()); j < std::lround(c.y()); ++j)
        for (long i = std::lround(a.x()); i < std::lround(c.x()); ++i) out.emplace(i, j, k);
  }
  return out;
}

TEST(CloudSink, AReducedCloudOccupiesEveryVoxelTheFullOneDoes) {
  // A scan's kind of cloud: dense points on a slanted wall (with noise) and a pillar.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 0.01);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 60000; ++i) {
    const double a = 3 * u(rng), b = 2 * u(rng);
    cloud.emplace_back(1 + a, 2 + 0.4 * a + n(rng), 0.5 + b);
  }
  for (int i = 0; i < 20000; ++i) {
    const double t = 2 * M_PI * u(rng);
    cloud.emplace_back(4 + 0.2 * std::cos(t), 4 + 0.2 * std::sin(t), 2.5 * u(rng));
  }
  const double voxel = 0.1;
  CloudSink sink("c.xyz", voxel, 20000);
  for (const Vec3& p : cloud) ASSERT_TRUE(sink.add(p));
  const std::vector<Vec3> reduced = sink.finish();
  EXPECT_LT(reduced.size(), 20000u);
  EXPECT_EQ(sink.points_read(), cloud.size());
  // Map bounds at three alignments to the sink's lattice.
  for (double shift : {0.0, 0.037, 0.05}) {
    const Vec3 lo = Vec3::Constant(-3.0 + shift), hi = Vec3::Constant(7.0 + shift);
    const auto full = occupied(cloud, lo, hi, voxel), small = occupied(reduced, lo, hi, voxel);
    for (const auto& v : full) ASSERT_TRUE(small.count(v)) << "shift " << shift;
    // Conservative, not wasteful: at most each cell's neighbours more.
    EXPECT_LT(small.size(), 8 * full.size()) << shift;
  }
}

TEST(CloudSink, BelowTheLimitThePointsStayAndWithoutAVoxelTheLimitRefuses) {
  CloudSink keep("c.xyz", 0.1, 10);
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(keep.add(Vec3(i, 0, 0)));
  const auto pts = keep.finish();
  ASSERT_EQ(pts.size(), 10u);
  EXPECT_EQ(pts[3], Vec3(3, 0, 0));
  CloudSink refuse("c.xyz", 0.0, 10);
  EXPECT_FALSE(refuse.accepts(11));
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(refuse.add(Vec3(i, 0, 0)));
  EXPECT_FALSE(refuse.add(Vec3(11, 0, 0)));
  // Reduced and still too many: one clear error.
  CloudSink dense("c.xyz", 0.01, 10);
  for (int i = 0; i < 100; ++i) dense.add(Vec3(i, i, i));
  EXPECT_THROW(dense.finish(), InputError);
}

}  // namespace
}  // namespace omnitraj
