// The whole way from obstacles to trajectory through the real program: `omnitraj map` writes a
// small seeded random map, `omnitraj corridor` the problem along a path on it, `omnitraj plan`
// the trajectory. The result is checked twice, by code that shares nothing with the planner:
// against the corridor (verify/independent_check.hpp) and against the map's own
// obstacles, with this file's closed-form distances to cylinders, tori and the bounds for
// points on every edge of the body at every sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "verify/independent_check.hpp"
#include "support/run_binary.hpp"

namespace omnitraj {
namespace {

using testing::CliRun;
using testing::read_json;
using testing::run_omnitraj;
using testing::shell_quote;
using testing::TempDir;
using V3 = Eigen::Vector3d;

V3 vec3(const nlohmann::json& j) { return V3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); }

struct Cylinder {
  double cx, cy, radius, z0, z1;
};
struct Torus {
  V3 center, axis;  // axis of unit length
  double radius, thickness;
};
Cylinder cylinder_of(const nlohmann::json& c) {
  return {c["center"][0].get<double>(), c["center"][1].get<double>(), c["radius"].get<double>(),
          c["z"][0].get<double>(), c["z"][1].get<double>()};
}
Torus torus_of(const nlohmann::json& r) {
  return {vec3(r["center"]), vec3(r["axis"]).normalized(), r["radius"].get<double>(),
          r["thickness"].get<double>()};
}

// Signed distance from x to a solid (negative inside), by its closed form.
double cylinder_distance(const Cylinder& c, const V3& x) {
  const double radial = std::hypot(x.x() - c.cx, x.y() - c.cy) - c.radius;
  const double axial = std::max(c.z0 - x.z(), x.z() - c.z1);
  if (radial <= 0 && axial <= 0) return std::max(radial, axial);
  return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
}

double torus_distance(const Torus& r, const V3& x) {
  const V3 d = x - r.center;
  const double h = d.dot(r.axis), rho = (d - h * r.axis).norm();
  return std::hypot(rho - r.radius, h) - r.thickness;
}

struct ObstacleReport {
  double min_clearance = 1e9;
  std::string nearest;
  double at_time = 0.0;
  int samples = 0;
};

// Points on each edge of the body's bounding cuboid of `shape` (the test vehicles are cuboids:
// every edge of the hull is an edge between two vertices differing in one coordinate).
std::vector<V3> edge_points(const std::vector<V3>& shape, int per_edge) {
  std::vector<V3> pts;
  for (std::size_t i = 0; i < shape.size(); ++i)
    for (std::size_t j = i + 1; j < shape.size(); ++j) {
      const V3 d = shape[j] - shape[i];
      const int differing = (std::abs(d.x()) > 1e-12) + (std::abs(d.y()) > 1e-12) + (std::abs(d.z()) > 1e-12);
      if (differing != 1) continue;
      for (int k = 0; k <= per_edge; ++k) pts.push_back(shape[i] + d * (double(k) / per_edge));
    }
  return pts;
}

ObstacleReport check_against_map(const nlohmann::json& traj, const nlohmann::json& map,
                                 const std::vector<V3>& shape) {
  const std::vector<V3> body = edge_points(shape, 10);
  const V3 lo = vec3(map["bounds"]["min"]), hi = vec3(map["bounds"]["max"]);
  std::vector<Cylinder> cylinders;
  std::vector<Torus> rings;
  for (const auto& c : map["cylinders"]) cylinders.push_back(cylinder_of(c));
  for (const auto& r : map["rings"]) rings.push_back(torus_of(r));
  ObstacleReport rep;
  auto note = [&](double d, const char* kind, std::size_t i, double t) {
    if (d >= rep.min_clearance) return;
    rep.min_clearance = d, rep.at_time = t;
    rep.nearest = *kind ? fmt::format("{}[{}]", kind, i) : "bounds";
  };
  for (const auto& s : traj["samples"]) {
    ++rep.samples;
    const double t = s["t"].get<double>();
    const V3 p = vec3(s["position"]);
    const auto& q = s["attitude"];
    const Eigen::Quaterniond quat(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                                  q[3].get<double>());
    const Eigen::Matrix3d R = quat.normalized().toRotationMatrix();
    for (const V3& b : body) {
      const V3 x = p + R * b;
      note(std::min((x - lo).minCoeff(), (hi - x).minCoeff()), "", 0, t);
      for (std::size_t i = 0; i < cylinders.size(); ++i)
        note(cylinder_distance(cylinders[i], x), "cylinders", i, t);
      for (std::size_t i = 0; i < rings.size(); ++i) note(torus_distance(rings[i], x), "rings", i, t);
    }
  }
  return rep;
}

std::vector<V3> shape_of(const nlohmann::json& problem) {
  std::vector<V3> shape;
  for (const auto& v : problem["vehicle"]["shape"]) shape.push_back(vec3(v));
  return shape;
}

class PipelineTest : public ::testing::TestWithParam<int> {};

TEST_P(PipelineTest, SmallRandomMapToAVerifiedCollisionFreeTrajectory) {
  const int seed = GetParam();
  TempDir dir;
  const std::string map = dir.file("map.json"), problem = dir.file("problem.json"),
                    traj = dir.file("traj.json");
  CliRun r = run_omnitraj(dir, fmt::format("map --seed {} --size 16,16,4 --cylinders 30 --rings 4 "
                                           "-q -o {}", seed, shell_quote(map)));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  r = run_omnitraj(dir, fmt::format("corridor {} -q -o {}", shell_quote(map), shell_quote(problem)));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  r = run_omnitraj(dir, fmt::format("plan {} -q -o {}", shell_quote(problem), shell_quote(traj)));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;

  const nlohmann::json m = read_json(map), t = read_json(traj), p = read_json(problem);
  ASSERT_GE(m["cylinders"].size(), 10u);  // the map is not trivially empty

  // The body stays inside the corridor and within the limits, on dense samples.
  const testing::IndependentReport corridor = testing::independent_check_files(traj, problem);
  EXPECT_TRUE(corridor.ok()) << corridor.describe();

  // And clear of the obstacles themselves, from the start to the goal.
  const ObstacleReport obstacles = check_against_map(t, m, shape_of(p));
  EXPECT_GT(obstacles.samples, 100);
  EXPECT_GT(obstacles.min_clearance, 0.0)
      << "the body touches " << obstacles.nearest << " at t = " << obstacles.at_time;
  EXPECT_LT((vec3(t["samples"].back()["position"]) - vec3(m["goal"])).norm(), 1e-6);
  EXPECT_LT((vec3(t["samples"].front()["position"]) - vec3(m["start"])).norm(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Seeds, PipelineTest, ::testing::Values(1, 2, 3));

// The independent obstacle distances above, against values worked out by hand: a check that
// can fail must itself be right.
TEST(PipelineTest, ClosedFormDistancesMatchHandValues) {
  const Cylinder cyl = cylinder_of({{"center", {0.0, 0.0}}, {"radius", 1.0}, {"z", {0.0, 2.0}}});
  EXPECT_NEAR(cylinder_distance(cyl, V3(3, 0, 1)), 2.0, 1e-12);
  EXPECT_NEAR(cylinder_distance(cyl, V3(0, 0, 1)), -1.0, 1e-12);
  EXPECT_NEAR(cylinder_distance(cyl, V3(0.5, 0, 5)), 3.0, 1e-12);
  EXPECT_NEAR(cylinder_distance(cyl, V3(4, 0, 6)), 5.0, 1e-12);  // from the rim (1, 0, 2)
  const Torus ring = torus_of({{"center", {0.0, 0.0, 0.0}}, {"axis", {0.0, 0.0, 2.0}},
                               {"radius", 2.0}, {"thickness", 0.5}});
  EXPECT_NEAR(torus_distance(ring, V3(0, 0, 0)), 1.5, 1e-12);   // the hole's centre
  EXPECT_NEAR(torus_distance(ring, V3(2, 0, 0)), -0.5, 1e-12);  // on the core circle
  EXPECT_NEAR(torus_distance(ring, V3(0, 2, 3)), 2.5, 1e-12);
  const std::vector<V3> cube = {{1, 1, 1},  {1, 1, -1},  {1, -1, 1},  {1, -1, -1},
                                {-1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}};
  EXPECT_EQ(edge_points(cube, 10).size(), 12u * 11u);
}

}  // namespace
}  // namespace omnitraj
