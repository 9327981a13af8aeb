// The receding-horizon flight's parts (fly/): the range sensor's rays end on the obstacles'
// surfaces, its noise is seeded; every return lies in a box of the revealed map; and a flight
// through a small hidden random map reaches the goal without touching it, with every replan
// logged.
#include <gtest/gtest.h>

#include "fly/flight_log.hpp"
#include "fly/range_sensor.hpp"
#include "fly/receding_horizon.hpp"
#include "fly/revealed_map.hpp"
#include "frontend/random_map.hpp"

namespace omnitraj {
namespace {

ObstacleMap one_box_and_cylinder() {
  ObstacleMap m;
  m.lo = Vec3(-20, -20, 0);
  m.hi = Vec3(20, 20, 6);
  m.boxes.push_back(Box{Vec3(3, -1, 0), Vec3(4, 1, 3)});
  Cylinder c;
  c.center = Eigen::Vector2d(0, 5);
  c.radius = 0.5;
  c.z0 = 0;
  c.z1 = 6;
  m.cylinders.push_back(c);
  return m;
}

TEST(RangeSensor, RaysEndOnTheSurfaces) {
  const ObstacleMap m = one_box_and_cylinder();
  RangeSensorOptions o;
  const RangeSensor sensor(m, o);
  const Vec3 p(0, 0, 1.5);
  EXPECT_NEAR(sensor.cast(p, Vec3::UnitX()), 3.0, 2e-3);   // the box's face at x = 3
  EXPECT_NEAR(sensor.cast(p, Vec3::UnitY()), 4.5, 2e-3);   // the cylinder at y = 5 - 0.5
  EXPECT_TRUE(std::isinf(sensor.cast(p, -Vec3::UnitX())));  // nothing within 8 m
  RangeSensorOptions shorter = o;
  shorter.range = 2.0;
  EXPECT_TRUE(std::isinf(RangeSensor(m, shorter).cast(p, Vec3::UnitX())));
}

TEST(RangeSensor, NoiseIsSeeded) {
  const ObstacleMap m = one_box_and_cylinder();
  RangeSensorOptions o;
  o.noise = 0.05;
  RangeSensor a(m, o), b(m, o);
  const RangeScan sa = a.scan(Vec3(0, 0, 1.5), Mat3::Identity());
  const RangeScan sb = b.scan(Vec3(0, 0, 1.5), Mat3::Identity());
  ASSERT_EQ(sa.hits.size(), sb.hits.size());
  ASSERT_FALSE(sa.hits.empty());
  for (std::size_t i = 0; i < sa.hits.size(); ++i) EXPECT_EQ(sa.hits[i], sb.hits[i]);
  o.seed = 2;
  RangeSensor c(m, o);
  const RangeScan sc = c.scan(Vec3(0, 0, 1.5), Mat3::Identity());
  ASSERT_EQ(sc.hits.size(), sa.hits.size());
  EXPECT_NE(sc.hits.front(), sa.hits.front());
  EXPECT_EQ(sa.rays, o.horizontal_rays * o.vertical_rays);
  RangeSensorOptions bad = o;
  bad.range = -1;
  EXPECT_NE(bad.validate().find("range"), std::string::npos);
}

TEST(RevealedMap, EveryReturnLiesInABox) {
  const ObstacleMap m = one_box_and_cylinder();
  RangeSensorOptions o;
  RangeSensor sensor(m, o);
  RevealedMap revealed(m.lo, m.hi, 0.1);
  const RangeScan scan = sensor.scan(Vec3(0, 0, 1.5), Mat3::Identity());
  revealed.add(scan.hits);
  EXPECT_GT(revealed.voxels(), 0);
  const ObstacleMap local = revealed.local(Vec3(-10, -10, -1e9), Vec3(10, 10, 1e9));
  ASSERT_FALSE(local.boxes.empty());
  for (const Vec3& h : scan.hits) {
    bool in = false;
    for (const Box& b : local.boxes)
      in = in || ((h.array() >= b.min.array() - 1e-9).all() && (h.array() <= b.max.array() + 1e-9).all());
    EXPECT_TRUE(in) << h.transpose();
  }
}

TEST(Fly, ReachesTheGoalThroughAHiddenMap) {
  RandomMapOptions ro;
  ro.size = Vec3(16, 16, 6);
  ro.cylinders = 30;
  ro.rings = 3;
  ro.seed = 3;
  const ObstacleMap world = random_map(ro);
  Vehicle vehicle;
  vehicle.shape = {Vec3(0.5, 0.5, 0.175), Vec3(0.5, -0.5, 0.175), Vec3(-0.5, 0.5, 0.175),
                   Vec3(-0.5, -0.5, 0.175), Vec3(0.5, 0.5, -0.175), Vec3(0.5, -0.5, -0.175),
                   Vec3(-0.5, 0.5, -0.175), Vec3(-0.5, -0.5, -0.175)};
  FlyOptions o;
  o.budget = 1.0;  // generous: the test is about the loop, not the latency
  o.compare_cold = true;
  int seen = 0;
  const FlightLog log = fly(world, *world.start, *world.goal, vehicle, o,
                            [&](const ReplanRecord&, const FlightLog&) { ++seen; });
  EXPECT_TRUE(log.reached) << log.outcome;
  EXPECT_TRUE(log.collision_free) << log.hidden_check.describe();
  EXPECT_EQ(seen, static_cast<int>(log.replans.size()));
  ASSERT_GT(log.replans.size(), 3u);
  EXPECT_GT(log.revealed.boxes.size(), 0u);
  EXPECT_GE(log.t.back(), log.flight_time - 1e-9);
  const FlightStatistics s = flight_statistics(log);
  EXPECT_GT(s.compared, 0);
  EXPECT_GT(s.switched, 0);
  const nlohmann::json j = flight_log_to_json(log, o, "random", *world.start, *world.goal);
  EXPECT_EQ(j["format"], kFlightFormat);
  EXPECT_EQ(j["replans"].size(), log.replans.size());
}

TEST(Quantile, IsLinearBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(quantile({1, 2}, 0.5), 1.5);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4, 5}, 1.0), 5.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

}  // namespace
}  // namespace omnitraj
