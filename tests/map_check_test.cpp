// MapChecker::check computes the distances at only some of its samples and bounds the rest by
// how far the body moved since a computed one. Its report must be the one that computing every
// sample gives: the same least clearance, at the same time, to the same obstacle, and the same
// collisions. Checked here against that reference on pose sequences that fly near, into and
// through obstacles, fast, slow and spinning.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "frontend/map_check.hpp"
#include "frontend/random_map.hpp"
#include "problem/plan_check.hpp"
#include "problem/scenarios.hpp"

namespace omnitraj {
namespace {

// The report as if every sample were computed: clearance() at each, in time order.
MapCheckReport every_sample(const MapChecker& checker, const std::vector<double>& t,
                            const std::vector<Vec3>& p, const std::vector<Vec4>& q) {
  MapCheckReport r;
  r.min_clearance = std::numeric_limits<double>::infinity();
  int who = -2;
  for (std::size_t k = 0; k < t.size(); ++k) {
    int near = -2;
    const double c = checker.clearance(p[k], rotation_matrix(q[k]), &near);
    ++r.samples;
    if (c <= 0.0) {
      ++r.colliding_samples;
      if (r.first_collision < 0.0) r.first_collision = t[k];
    }
    if (c < r.min_clearance) r.min_clearance = c, r.at_time = t[k], who = near;
  }
  r.collision_free = r.colliding_samples == 0;
  r.nearest = who == -1 ? "bounds" : who >= 0 ? checker.map().obstacle_name(who) : "";
  return r;
}

struct Poses {
  std::vector<double> t;
  std::vector<Vec3> p;
  std::vector<Vec4> q;
};

// A flight of `n` samples 0.01 s apart: speed `speed` along a slowly turning heading, the
// attitude turning at `spin` rad/s about a random axis.
Poses flight(std::mt19937& rng, const ObstacleMap& map, int n, double speed, double spin) {
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-1.0, 1.0);
  Poses f;
  const Vec3 lo = map.lo + Vec3::Constant(0.8), hi = map.hi - Vec3::Constant(0.8);
  Vec3 p = lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
  Vec3 heading = Vec3(s(rng), s(rng), 0.3 * s(rng)).normalized();
  const Vec3 axis = Vec3(s(rng), s(rng), s(rng)).normalized();
  // From this test's own generator (UnitRandom draws from std::rand, shared by every test).
  Eigen::Quaterniond q(s(rng), s(rng), s(rng), s(rng));
  q.normalize();
  const double dt = 0.01;
  for (int k = 0; k < n; ++k) {
    f.t.push_back(k * dt);
    f.p.push_back(p);
    f.q.push_back(Vec4(q.w(), q.x(), q.y(), q.z()));
    heading = (heading + 0.02 * Vec3(s(rng), s(rng), 0.3 * s(rng))).normalized();
    p += speed * dt * heading;
    // Turn back 0.8 m from the bounds: near them, rarely through them.
    for (int d = 0; d < 3; ++d)
      if ((p[d] < lo[d] && heading[d] < 0) || (p[d] > hi[d] && heading[d] > 0))
        heading[d] = -heading[d];
    q = Eigen::Quaterniond(Eigen::AngleAxisd(spin * dt, axis)) * q;
  }
  return f;
}

void expect_same(const MapCheckReport& a, const MapCheckReport& b, const std::string& what) {
  EXPECT_EQ(a.samples, b.samples) << what;
  EXPECT_EQ(a.collision_free, b.collision_free) << what;
  EXPECT_EQ(a.colliding_samples, b.colliding_samples) << what;
  EXPECT_EQ(a.first_collision, b.first_collision) << what;
  EXPECT_EQ(a.min_clearance, b.min_clearance) << what;
  EXPECT_EQ(a.at_time, b.at_time) << what;
  EXPECT_EQ(a.nearest, b.nearest) << what;
}

TEST(MapCheck, SkippedSamplesChangeNoReport) {
  const Vehicle body = paper_vehicle();
  int collided = 0, clear = 0, near_miss = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    RandomMapOptions o;  // dense maps, where flights collide, and sparse ones, where they pass
    o.size = Vec3(14, 12, 4);
    o.cylinders = seed <= 3 ? 40 : 4;
    o.rings = seed <= 3 ? 6 : 1;
    o.seed = seed;
    o.free_radius = 1.0;
    ObstacleMap map = random_map(o);
    map.boxes.push_back({Vec3(6, 5, 0), Vec3(7.5, 6, 2.5)});
    const MapChecker checker(map, body.shape, MapCheckOptions{});
    std::mt19937 rng(static_cast<unsigned>(100 + seed));
    for (const double speed : {0.3, 1.5, 4.0})
      for (const double spin : {0.0, 1.0, 6.0}) {
        const Poses f = flight(rng, map, seed <= 3 ? 400 : 150, speed, spin);
        const MapCheckReport got = checker.check(f.t, f.p, f.q);
        expect_same(got, every_sample(checker, f.t, f.p, f.q),
                    "seed " + std::to_string(seed) + ", speed " + std::to_string(speed) +
                        ", spin " + std::to_string(spin));
        if (!got.collision_free) ++collided;
        else if (got.min_clearance < MapCheckOptions{}.exact_within) ++near_miss;
        else ++clear;
      }
  }
  // The flights must exercise all three outcomes, or the comparison above proves little.
  EXPECT_GE(collided, 10);
  EXPECT_GE(near_miss, 5);
  RecordProperty("collided", collided);
  RecordProperty("near_miss", near_miss);
  RecordProperty("clear", clear);
}

// A flight that first dips through the floor (a clearance far below 0) and later flies into
// a cylinder (clearance 0 there, the sets touch): every sample inside the cylinder is a
// collision, though it lies well above the least clearance.
TEST(MapCheck, EveryCollidingSampleIsCountedAfterADeeperOne) {
  ObstacleMap map;
  map.lo = Vec3(0, 0, 0), map.hi = Vec3(10, 10, 4);
  map.cylinders.push_back({Eigen::Vector2d(6, 5), 0.3, 0.0, 4.0});
  const MapChecker checker(map, paper_vehicle().shape, MapCheckOptions{});
  Poses f;
  const auto add = [&](const Vec3& p) {
    f.t.push_back(0.01 * static_cast<double>(f.t.size()));
    f.p.push_back(p);
    f.q.push_back(Vec4(1, 0, 0, 0));
  };
  for (int k = 0; k <= 100; ++k) add(Vec3(2, 5, 2.0 - 2.3 * std::sin(M_PI * k / 100)));
  for (int k = 1; k <= 300; ++k) add(Vec3(2 + 4.0 * k / 300, 5, 2));  // into the cylinder
  for (int k = 1; k <= 100; ++k) add(Vec3(6, 5, 2));                  // and stays there
  const MapCheckReport got = checker.check(f.t, f.p, f.q);
  expect_same(got, every_sample(checker, f.t, f.p, f.q), "floor, then cylinder");
  EXPECT_LT(got.min_clearance, -0.2);
  EXPECT_GT(got.colliding_samples, 150);
}

// In contact the clearance is minus the depth: a level body 0.1 m into a box's face, and
// 0.05 m into a cylinder's side.
TEST(MapCheck, ContactReportsThePenetrationDepth) {
  ObstacleMap map;
  map.lo = Vec3(0, 0, 0), map.hi = Vec3(10, 10, 4);
  map.boxes.push_back({Vec3(5, 3, 1), Vec3(8, 7, 3)});
  map.cylinders.push_back({Eigen::Vector2d(2, 8), 0.4, 0.0, 4.0});
  const MapChecker checker(map, paper_vehicle().shape, MapCheckOptions{});
  int who = -2;
  EXPECT_NEAR(checker.clearance(Vec3(4.6, 5, 2), Mat3::Identity(), &who), -0.1, 1e-6);
  EXPECT_EQ(who, 1);  // boxes[0], after the cylinder
  EXPECT_NEAR(checker.clearance(Vec3(2, 8 - 0.4 - 0.5 + 0.05, 2), Mat3::Identity(), &who), -0.05, 1e-3);
  EXPECT_EQ(who, 0);
  EXPECT_NEAR(checker.clearance(Vec3(4.3, 5, 2), Mat3::Identity()), 0.2, 1e-6);  // apart
}

// Fewer samples than one stride, one sample and none.
TEST(MapCheck, ShortSequencesAreCheckedWhole) {
  ObstacleMap map;
  map.lo = Vec3(0, 0, 0), map.hi = Vec3(10, 10, 4);
  map.cylinders.push_back({Eigen::Vector2d(5, 5), 0.3, 0.0, 4.0});
  const MapChecker checker(map, paper_vehicle().shape, MapCheckOptions{});
  const Vec4 level(1, 0, 0, 0);
  for (const int n : {0, 1, 3, 17}) {
    Poses f;
    for (int k = 0; k < n; ++k) {
      f.t.push_back(0.01 * k);
      f.p.push_back(Vec3(4.0 + 0.05 * k, 5, 2));  // into the cylinder from x = 4
      f.q.push_back(level);
    }
    expect_same(checker.check(f.t, f.p, f.q), every_sample(checker, f.t, f.p, f.q),
                std::to_string(n) + " samples");
  }
}

}  // namespace
}  // namespace omnitraj
