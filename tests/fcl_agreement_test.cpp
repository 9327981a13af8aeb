// The hand-written GJK of the obstacle check (frontend/gjk.hpp) against FCL on 100 000 random
// poses of the paper's body near each kind of convex solid the check measures (vertical
// cylinders, the capsules of a torus's cover, boxes, a mesh's triangles): the same contact
// verdict, and the same distance to 1e-5 m, wherever the two are not within rounding of
// touching. The check keeps GJK for the solids on the strength of this test (and of the
// measurement in bench/micro/frontend_bench.cpp); a mesh's triangles go to FCL.
#include <random>

#include <gtest/gtest.h>

#include "frontend/convex_obstacles.hpp"
#include "frontend/fcl_geometry.hpp"
#include "frontend/fcl_mesh_distance.hpp"
#include "frontend/gjk.hpp"

namespace omnitraj {
namespace {

std::vector<Vec3> paper_body() {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.175 : -0.175);
  return v;
}

// The solid as an FCL object, by the conversion the check uses (frontend/fcl_geometry.hpp).
fcl::CollisionObjectd fcl_solid(const ConvexObstacle& o) {
  fcl::Transform3d T;
  auto g = fcl_geometry(o, T);
  fcl::CollisionObjectd object(g, T);
  object.computeAABB();
  return object;
}

ConvexObstacle random_solid(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.1, 1.5);
  ConvexObstacle o;
  const Vec3 c(u(rng), u(rng), u(rng));
  switch (kind) {
    case 0:
      o.kind = ConvexObstacle::Kind::cylinder;
      o.radius = s(rng) * 0.5;
      o.a = c - Vec3(0, 0, s(rng)), o.b = c + Vec3(0, 0, s(rng));
      break;
    case 1: {
      o.kind = ConvexObstacle::Kind::capsule;
      o.radius = s(rng) * 0.3;
      const Vec3 d = Vec3(u(rng), u(rng), u(rng)).normalized() * s(rng);
      o.a = c - d, o.b = c + d;
      break;
    }
    case 2:
      o.kind = ConvexObstacle::Kind::box;
      o.a = c - Vec3(s(rng), s(rng), s(rng)) * 0.5, o.b = c + Vec3(s(rng), s(rng), s(rng)) * 0.5;
      break;
    default:
      o.kind = ConvexObstacle::Kind::triangle;
      o.a = c + Vec3(u(rng), u(rng), u(rng)) * 1.5;
      o.b = c + Vec3(u(rng), u(rng), u(rng)) * 1.5;
      o.c = c + Vec3(u(rng), u(rng), u(rng)) * 1.5;
  }
  return o;
}

TEST(FclAgreement, GjkAndFclAgreeOnOneHundredThousandPoses) {
  const std::vector<Vec3> shape = paper_body();
  fcl::CollisionObjectd body(fcl_hull(shape));
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  int compared = 0, contacts = 0, near = 0;
  const int kPoses = 100000;
  for (int trial = 0; trial < kPoses; ++trial) {
    const int kind = trial % 4;
    const ConvexObstacle o = random_solid(rng, kind);
    const Vec3 p(u(rng), u(rng), u(rng));
    const Mat3 R = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    std::vector<Vec3> world;
    for (const Vec3& v : shape) world.push_back(p + R * v);
    const auto body_support = [&](const Vec3& d) {
      std::size_t arg = 0;
      for (std::size_t l = 1; l < world.size(); ++l)
        if (d.dot(world[l]) > d.dot(world[arg])) arg = l;
      return world[arg];
    };
    const GjkResult g = gjk_distance(body_support, [&](const Vec3& d) { return o.support(d); },
                                     1e-9, 200);
    body.setTransform(fcl_pose(p, R));
    body.computeAABB();
    const fcl::CollisionObjectd solid = fcl_solid(o);
    fcl::DistanceRequestd request;
    request.distance_tolerance = 1e-10;
    fcl::DistanceResultd result;
    fcl::distance(&body, &solid, request, result);
    const double d_fcl = std::max(0.0, result.min_distance);
    const double d_gjk = g.intersecting ? 0.0 : g.lower;
    ++compared;
    if (d_fcl == 0.0 && d_gjk == 0.0) {
      ++contacts;
      continue;
    }
    if (std::min(d_fcl, d_gjk) < 1e-6 && std::max(d_fcl, d_gjk) < 1e-5) {
      --compared, ++near;  // touching within rounding: either verdict is right
      continue;
    }
    ASSERT_EQ(d_gjk == 0.0, d_fcl == 0.0)
        << "trial " << trial << " kind " << kind << ": GJK " << d_gjk << ", FCL " << d_fcl;
    ASSERT_NEAR(d_gjk, d_fcl, 1e-5) << "trial " << trial << " kind " << kind;
    // GJK's value is a lower bound: never above FCL's beyond their tolerances.
    ASSERT_LE(d_gjk, d_fcl + 1e-7) << "trial " << trial << " kind " << kind;
  }
  EXPECT_GE(compared, kPoses * 99 / 100);
  EXPECT_GT(contacts, kPoses / 20);  // both verdicts were exercised
  EXPECT_GT(kPoses - contacts - near, kPoses / 10);
}

// FclMeshDistance (the check's mesh part) against GJK on the same triangles, one at a time.
TEST(FclAgreement, MeshDistanceIsTheLeastOverItsTriangles) {
  const std::vector<Vec3> shape = paper_body();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  TriangleMesh mesh;
  for (int t = 0; t < 60; ++t) {
    const ConvexObstacle o = random_solid(rng, 3);
    const int base = static_cast<int>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), {o.a * 2.0, o.b * 2.0, o.c * 2.0});
    mesh.faces.push_back({base, base + 1, base + 2});
  }
  const FclMeshDistance fcl_mesh(mesh, shape);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const Mat3 R = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    std::vector<Vec3> world;
    for (const Vec3& v : shape) world.push_back(p + R * v);
    double least = 1e300;
    for (const auto& f : mesh.faces) {
      ConvexObstacle o;
      o.kind = ConvexObstacle::Kind::triangle;
      o.a = mesh.vertices[f[0]], o.b = mesh.vertices[f[1]], o.c = mesh.vertices[f[2]];
      const GjkResult g = gjk_distance(
          [&](const Vec3& d) {
            std::size_t arg = 0;
            for (std::size_t l = 1; l < world.size(); ++l)
              if (d.dot(world[l]) > d.dot(world[arg])) arg = l;
            return world[arg];
          },
          [&](const Vec3& d) { return o.support(d); }, 1e-10, 200);
      least = std::min(least, g.intersecting ? 0.0 : g.lower);
    }
    int face = -2;
    const double d = fcl_mesh.signed_distance(p, R, &face);
    if (least > 1e-5) {
      ASSERT_NEAR(d, least, 2e-6) << trial;
      ASSERT_LE(d, least) << trial;  // a lower bound
      ASSERT_GE(face, 0);
    } else if (least == 0.0) {
      ASSERT_LE(d, 0.0) << trial;
    }
  }
}

}  // namespace
}  // namespace omnitraj
