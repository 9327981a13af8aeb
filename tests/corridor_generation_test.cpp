// The corridor from a path: every polytope is free of the map's obstacles (checked against the
// obstacles' own surfaces, sampled densely, and by exact convex distance), keeps the promised
// clearance, lies in the map, contains its path segment, and consecutive polytopes overlap by
// enough to hold the whole body (checked with the body itself). Also the geometry under it:
// GJK distances against closed-form ones, the capsule cover of a torus, and the obstacle check
// of a body pose.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "problem/scenarios.hpp"
#include "frontend/convex_obstacles.hpp"
#include "frontend/corridor_generator.hpp"
#include "frontend/gjk.hpp"
#include "frontend/map_check.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/random_map.hpp"

namespace omnitraj {
namespace {

Mat3 rotation(const Vec4& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// ---------------------------------------------------------------- GJK

auto point_support(const Vec3& p) {
  return [p](const Vec3&) { return p; };
}
auto box_support(const Vec3& lo, const Vec3& hi) {
  return [lo, hi](const Vec3& d) {
    return Vec3(d.x() >= 0 ? hi.x() : lo.x(), d.y() >= 0 ? hi.y() : lo.y(),
                d.z() >= 0 ? hi.z() : lo.z());
  };
}

TEST(Gjk, DistancesMatchClosedForms) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n = 0; n < 200; ++n) {
    const Vec3 lo(u(rng), u(rng), u(rng));
    const Vec3 hi = lo + Vec3(1 + std::abs(u(rng)), 0.5 + std::abs(u(rng)), 0.2 + std::abs(u(rng)));
    const Vec3 p(3 * u(rng), 3 * u(rng), 3 * u(rng));
    const double exact = (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
    const GjkResult r = gjk_distance(point_support(p), box_support(lo, hi));
    EXPECT_LE(r.lower, exact + 1e-9);
    EXPECT_GE(r.upper, exact - 1e-9);
    EXPECT_NEAR(r.lower, exact, 1e-7);
    // Two boxes: the distance is the norm of the per-axis gaps.
    const Vec3 lo2 = hi + Vec3(u(rng), u(rng), u(rng)), hi2 = lo2 + Vec3(1, 1, 1);
    const Vec3 gap = (lo2 - hi).cwiseMax(lo - hi2).cwiseMax(0.0);
    const GjkResult b = gjk_distance(box_support(lo, hi), box_support(lo2, hi2));
    EXPECT_NEAR(b.lower, gap.norm(), 1e-7);
    EXPECT_EQ(b.intersecting, gap.norm() == 0.0);
  }
}

TEST(Gjk, CurvedSolidsAgainstClosedForms) {
  ConvexObstacle cyl;
  cyl.kind = ConvexObstacle::Kind::cylinder;
  cyl.a = Vec3(0, 0, 0), cyl.b = Vec3(0, 0, 2), cyl.radius = 0.5;
  ConvexObstacle cap;
  cap.kind = ConvexObstacle::Kind::capsule;
  cap.a = Vec3(-1, 3, 1), cap.b = Vec3(1, 3, 1), cap.radius = 0.25;
  auto sup = [](const ConvexObstacle& o) { return [&o](const Vec3& d) { return o.support(d); }; };
  // A cube beside the cylinder, face parallel to the axis: the gap along x.
  const GjkResult a = gjk_distance(box_support(Vec3(1.2, -0.5, 0.5), Vec3(2, 0.5, 1.5)), sup(cyl));
  EXPECT_NEAR(a.lower, 0.7, 1e-6);
  // Above the top cap.
  const GjkResult b = gjk_distance(box_support(Vec3(-0.2, -0.2, 2.3), Vec3(0.2, 0.2, 3)), sup(cyl));
  EXPECT_NEAR(b.lower, 0.3, 1e-6);
  // Off the rim: the nearest cube corner (1, 1, 3) to the rim point (1/sqrt2)(0.5,0.5) at z 2.
  const GjkResult c = gjk_distance(box_support(Vec3(1, 1, 3), Vec3(2, 2, 4)), sup(cyl));
  EXPECT_NEAR(c.lower, std::hypot(std::sqrt(2.0) - 0.5, 1.0), 1e-6);
  // A point and the capsule.
  const GjkResult d = gjk_distance(point_support(Vec3(0, 4, 1)), sup(cap));
  EXPECT_NEAR(d.lower, 0.75, 1e-6);
  // Overlapping.
  const GjkResult e = gjk_distance(box_support(Vec3(0.3, -0.1, 0.5), Vec3(1, 0.1, 1)), sup(cyl));
  EXPECT_TRUE(e.intersecting);
  EXPECT_EQ(e.lower, 0.0);
}

TEST(Gjk, StopAboveKeepsTheBoundsAndTheNearDistances) {
  // A cube and a cylinder at random offsets (curved: many iterations to converge). With
  // stop_above the loop may end early, but only where the distance is at least stop_above,
  // and the lower bound stays a lower bound; nearer pairs converge as without it.
  ConvexObstacle cyl;
  cyl.kind = ConvexObstacle::Kind::cylinder;
  cyl.a = Vec3(0, 0, 0), cyl.b = Vec3(0, 0, 2), cyl.radius = 0.5;
  const auto sup = [&cyl](const Vec3& d) { return cyl.support(d); };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  int stopped_early = 0;
  for (int n = 0; n < 300; ++n) {
    const Vec3 lo(u(rng), u(rng), u(rng) + 1.0), hi = lo + Vec3(0.4, 0.3, 0.2);
    const GjkResult full = gjk_distance(box_support(lo, hi), sup, 1e-7, 200);
    const double stop = 0.6;
    const GjkResult cut = gjk_distance(box_support(lo, hi), sup, 1e-7, 200, stop);
    EXPECT_LE(cut.lower, full.upper + 1e-12) << n;
    if (full.lower < stop - 1e-6) {
      EXPECT_EQ(cut.lower, full.lower) << n;
      EXPECT_EQ(cut.iterations, full.iterations) << n;
    } else {
      EXPECT_GE(cut.lower, std::min(stop, full.lower) - 1e-6) << n;
      stopped_early += cut.iterations < full.iterations;
    }
  }
  EXPECT_GT(stopped_early, 10);  // the option did something
}

TEST(ConvexCover, CapsulesContainTheTorus) {
  ObstacleMap m;
  m.lo = Vec3(-5, -5, -5), m.hi = Vec3(5, 5, 5);
  m.rings.push_back({Vec3(0.3, -0.2, 0.5), Vec3(1, 2, 0.5).normalized(), 1.3, 0.15});
  for (int segments : {8, 24, 256}) {
    const auto cover = convex_cover(m, segments);
    ASSERT_EQ(static_cast<int>(cover.size()), segments);
    const Ring& r = m.rings[0];
    const Vec3 n = r.axis, h = Vec3::UnitX().cross(n).normalized(), v = n.cross(h);
    for (int i = 0; i < 360; ++i)
      for (int j = 0; j < 24; ++j) {
        const double a = 2 * M_PI * (i + 0.37) / 360, b = 2 * M_PI * j / 24;
        const Vec3 radial = std::cos(a) * h + std::sin(a) * v;
        const Vec3 p = r.center + (r.radius + r.thickness * std::cos(b)) * radial +
                       r.thickness * std::sin(b) * n;
        double best = 1e9;
        for (const auto& c : cover) best = std::min(best, (c.project(p) - p).norm());
        ASSERT_LE(best, 1e-12) << "segments " << segments;  // inside some capsule
      }
    // The cover sticks out of the torus by at most twice the sagitta s (at a chord's middle,
    // on the inner side: the chord is s inside the circle and the radius is s larger).
    const double s2 = 2.0 * ring_cover_excess(r.radius, segments);
    for (const auto& c : cover) {
      const Vec3 mid = 0.5 * (c.a + c.b);
      const Vec3 inner = mid - (mid - r.center).normalized() * c.radius;
      EXPECT_LE(distance(r, inner), s2 + 1e-12);
      EXPECT_GE(distance(r, inner), 0.9 * s2);  // and that bound is tight
      const Vec3 outer = c.a + (c.a - r.center).normalized() * c.radius;
      EXPECT_LE(distance(r, outer), s2 + 1e-12);
    }
  }
}

TEST(MapCheck, BodyPosesAgainstACylinder) {
  ObstacleMap m;
  m.lo = Vec3(0, 0, 0), m.hi = Vec3(10, 10, 4);
  m.cylinders.push_back({Eigen::Vector2d(5, 5), 0.3, 0.0, 4.0});
  const Vehicle body = paper_vehicle();
  const MapChecker check(m, body.shape, MapCheckOptions{});
  // Level body beside the cylinder: the face x = p.x - 0.5 is `gap` from the surface.
  for (double gap : {0.2, 0.05, 0.001}) {
    const double c = check.clearance(Vec3(5.3 + 0.5 + gap, 5, 2), Mat3::Identity());
    EXPECT_NEAR(c, gap, 1e-6);
  }
  EXPECT_LE(check.clearance(Vec3(5.7, 5, 2), Mat3::Identity()), 0.0);  // 10 cm into it
  // Yawed by 45 degrees the corner leads: it reaches sqrt(2)/2 from the centre.
  const Mat3 yaw = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(check.clearance(Vec3(5.3 + 0.2 + std::sqrt(0.5), 5, 2), yaw), 0.2, 1e-6);
  // Bounds: the lowest vertex is 0.175 below the centre.
  int who = 0;
  EXPECT_NEAR(check.clearance(Vec3(2, 2, 0.3), Mat3::Identity(), &who), 0.125, 1e-12);
  EXPECT_EQ(who, -1);
  EXPECT_LT(check.clearance(Vec3(2, 2, 0.1), Mat3::Identity()), 0.0);
}

// ---------------------------------------------------------------- corridors on random maps

struct Case {
  ObstacleMap map;
  FrontendResult front;
};

// Small maps at the paper's density, with a box; the seeds whose corners are closed off (no
// path at the default clearance) are skipped, and at least three must remain.
std::vector<Case> make_cases() {
  std::vector<Case> cases;
  for (std::uint64_t seed = 1; seed <= 8 && cases.size() < 4; ++seed) {
    RandomMapOptions o;
    o.size = Vec3(18, 14, 4);
    o.cylinders = 30;
    o.rings = 4;
    o.seed = seed;
    o.free_radius = 2.0;
    Case c;
    c.map = random_map(o);
    c.map.boxes.push_back({Vec3(8, 3, 0), Vec3(9.5, 5, 2.5)});
    try {
      c.front = run_frontend(c.map, *c.map.start, *c.map.goal, FrontendOptions{}, paper_vehicle());
    } catch (const PathNotFound&) {
      continue;
    }
    cases.push_back(std::move(c));
  }
  EXPECT_GE(cases.size(), 3u);
  return cases;
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all = make_cases();
  return all;
}

// Points on the surfaces of the map's obstacles, about `h` apart.
std::vector<std::pair<Vec3, int>> surface_samples(const ObstacleMap& m, double h) {
  std::vector<std::pair<Vec3, int>> out;
  int id = 0;
  for (const auto& c : m.cylinders) {
    const int na = std::max(8, int(2 * M_PI * c.radius / h)), nz = std::max(2, int((c.z1 - c.z0) / h));
    for (int i = 0; i < na; ++i)
      for (int k = 0; k <= nz; ++k) {
        const double a = 2 * M_PI * i / na;
        out.push_back({Vec3(c.center.x() + c.radius * std::cos(a), c.center.y() + c.radius * std::sin(a),
                            c.z0 + (c.z1 - c.z0) * k / nz), id});
      }
    ++id;
  }
  for (const auto& r : m.rings) {
    const Vec3 n = r.axis, u = (std::abs(n.x()) < 0.9 ? n.cross(Vec3::UnitX()) : n.cross(Vec3::UnitY())).normalized(), v = n.cross(u);
    const int na = int(2 * M_PI * r.radius / h), nb = std::max(8, int(2 * M_PI * r.thickness / h));
    for (int i = 0; i < na; ++i)
      for (int j = 0; j < nb; ++j) {
        const double a = 2 * M_PI * i / na, b = 2 * M_PI * j / nb;
        const Vec3 radial = std::cos(a) * u + std::sin(a) * v;
        out.push_back({r.center + (r.radius + r.thickness * std::cos(b)) * radial + r.thickness * std::sin(b) * n, id});
      }
    ++id;
  }
  for (const auto& b : m.boxes) {
    const Vec3 size = b.max - b.min;
    const int nx = int(size.x() / h) + 1, ny = int(size.y() / h) + 1, nz = int(size.z() / h) + 1;
    for (int i = 0; i <= nx; ++i)
      for (int j = 0; j <= ny; ++j)
        for (int k = 0; k <= nz; ++k) {
          if (i != 0 && i != nx && j != 0 && j != ny && k != 0 && k != nz) continue;
          out.push_back({b.min + size.cwiseProduct(Vec3(double(i) / nx, double(j) / ny, double(k) / nz)), id});
        }
    ++id;
  }
  return out;
}

TEST(CorridorGeneration, EveryPolytopeIsFreeOfTheObstaclesWithTheClearance) {
  const CorridorOptions defaults;
  for (const Case& c : cases()) {
    const auto seed = c.map.generator["seed"].get<int>();
    const auto& polys = c.front.corridor.polytopes;
    ASSERT_GE(polys.size(), 2u);
    // Against the obstacles' own surfaces: a convex set that meets a solid meets its surface
    // (the polytope contains free points, so it cannot lie inside the solid).
    const double h = 0.02;
    const auto samples = surface_samples(c.map, h);
    for (std::size_t i = 0; i < polys.size(); ++i)
      for (const auto& [p, id] : samples)
        ASSERT_GE(polys[i].signed_distance(p), defaults.clearance - h)
            << "seed " << seed << " polytope " << i << " obstacle " << c.map.obstacle_name(id);
    // Exactly, by convex distance between the polytope (hull of its vertices) and each solid
    // (tori by a fine capsule cover, which contains them).
    const auto solids = convex_cover(c.map, 256);
    for (std::size_t i = 0; i < polys.size(); ++i) {
      const auto& V = polys[i].vertices;
      auto hull = [&V](const Vec3& d) {
        std::size_t best = 0;
        for (std::size_t k = 1; k < V.size(); ++k)
          if (d.dot(V[k]) > d.dot(V[best])) best = k;
        return V[best];
      };
      for (const auto& s : solids) {
        const GjkResult g = gjk_distance(hull, [&s](const Vec3& d) { return s.support(d); }, 1e-9, 500);
        ASSERT_GE(g.upper, defaults.clearance * (1 - 1e-6))
            << "seed " << seed << " polytope " << i << " obstacle " << c.map.obstacle_name(s.source);
      }
      // Inside the map's bounds, less the clearance.
      for (const Vec3& v : V) {
        EXPECT_GE((v - c.map.lo).minCoeff(), defaults.clearance - 1e-9);
        EXPECT_GE((c.map.hi - v).minCoeff(), defaults.clearance - 1e-9);
      }
    }
  }
}

TEST(CorridorGeneration, PolytopesHoldTheirSegmentsAndOverlapEnoughForTheBody) {
  const auto shape = paper_vehicle().shape;
  for (const Case& c : cases()) {
    const auto seed = c.map.generator["seed"].get<int>();
    const Corridor& k = c.front.corridor;
    const auto& polys = k.polytopes;
    ASSERT_EQ(k.path.size(), polys.size() + 1);
    ASSERT_EQ(k.joints.size(), polys.size() - 1);
    for (std::size_t i = 0; i < polys.size(); ++i) {
      // Convex: both ends inside means the whole segment is inside.
      EXPECT_LT(polys[i].signed_distance(k.path[i]), 0.0);
      EXPECT_LT(polys[i].signed_distance(k.path[i + 1]), 0.0);
      // Bounded and not flat.
      EXPECT_GE(polys[i].vertices.size(), 4u);
    }
    // Each joint: the body at the reported pose is inside BOTH neighbours with the margin.
    const double margin = c.front.problem.settings.safety_margin;
    for (std::size_t i = 0; i < k.joints.size(); ++i) {
      const Mat3 R = rotation(k.joints[i].attitude);
      for (const Vec3& v : shape) {
        const Vec3 w = k.joints[i].position + R * v;
        EXPECT_LE(polys[i].signed_distance(w), -margin) << "seed " << seed << " joint " << i;
        EXPECT_LE(polys[i + 1].signed_distance(w), -margin) << "seed " << seed << " joint " << i;
      }
    }
    // Start and goal: the level body fits in the first and last polytope.
    for (const Vec3& v : shape) {
      EXPECT_LE(polys.front().signed_distance(*c.map.start + v), -margin);
      EXPECT_LE(polys.back().signed_distance(*c.map.goal + v), -margin);
    }
    // The problem carries the corridor as it was generated.
    ASSERT_EQ(c.front.problem.corridor.size(), polys.size());
  }
}

TEST(CorridorGeneration, RefusesAPathThroughAnObstacle) {
  ObstacleMap m;
  m.lo = Vec3(0, 0, 0), m.hi = Vec3(10, 6, 4);
  m.cylinders.push_back({Eigen::Vector2d(5, 3), 0.3, 0.0, 4.0});
  const auto shape = paper_vehicle().shape;
  try {
    generate_corridor(m, {Vec3(1.5, 3, 2), Vec3(8.5, 3, 2)}, shape, CorridorOptions{});
    ADD_FAILURE() << "a segment through a cylinder was accepted";
  } catch (const CorridorError& e) {
    EXPECT_NE(std::string(e.what()).find("cylinders[0]"), std::string::npos) << e.what();
  }
  // A path hugging a wall too closely for the body at the start.
  EXPECT_THROW(generate_corridor(m, {Vec3(0.3, 1, 2), Vec3(2, 1, 2)}, shape, CorridorOptions{}),
               CorridorError);
  // A room, an arm 0.8 m wide and 1 m high, another room: the level body (1 m wide) does not
  // fit in the arm, the rolled one (1 m tall) not under the 1 m ceiling, so the polytope along
  // the arm cannot share the body with the first room's (start and goal have room to spare).
  ObstacleMap tight;
  tight.lo = Vec3(0, 0, 0), tight.hi = Vec3(12, 6, 1.0);
  tight.boxes.push_back({Vec3(5, 0, 0), Vec3(9, 2.6, 1.0)});
  tight.boxes.push_back({Vec3(5, 3.4, 0), Vec3(9, 6, 1.0)});
  try {
    generate_corridor(tight, {Vec3(1.5, 3, 0.5), Vec3(4, 3, 0.5), Vec3(10.5, 3, 0.5)}, shape,
                      CorridorOptions{});
    ADD_FAILURE() << "an overlap too small for the body was accepted";
  } catch (const CorridorError& e) {
    EXPECT_NE(std::string(e.what()).find("overlap too little"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace omnitraj
