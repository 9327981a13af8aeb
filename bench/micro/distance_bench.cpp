// distance/gjk/<kind> and distance/fcl/<kind>: one distance query between the paper's body
// (1.0 x 1.0 x 0.35 m) and one convex solid, by the obstacle check's hand-written GJK and by
// FCL (the body as the convex polyhedron of its hull; cylinders, capsules and boxes as FCL's
// primitives, a triangle as a one-triangle BVH), over the same 1024 random poses and solids.
// Kinds: 0 vertical cylinder, 1 capsule (a torus's cover), 2 box, 3 triangle. The check keeps
// GJK for a kind only where it is the faster one (tests/fcl_agreement_test.cpp checks that the
// two agree).
#include <random>

#include <benchmark/benchmark.h>

#include "frontend/convex_obstacles.hpp"
#include "frontend/fcl_geometry.hpp"
#include "frontend/gjk.hpp"

namespace omnitraj::bench {
namespace {

struct Case {
  ConvexObstacle solid;
  Vec3 p;
  Mat3 R;
};

std::vector<Vec3> body_shape() {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.175 : -0.175);
  return v;
}

std::vector<Case> cases(int kind) {
  std::mt19937_64 rng(17 + kind);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.1, 1.5);
  std::vector<Case> out;
  for (int i = 0; i < 1024; ++i) {
    Case c;
    ConvexObstacle& o = c.solid;
    const Vec3 m(u(rng), u(rng), u(rng));
    if (kind == 0) {
      o.kind = ConvexObstacle::Kind::cylinder, o.radius = 0.5 * s(rng);
      o.a = m - Vec3(0, 0, s(rng)), o.b = m + Vec3(0, 0, s(rng));
    } else if (kind == 1) {
      o.kind = ConvexObstacle::Kind::capsule, o.radius = 0.3 * s(rng);
      const Vec3 d = Vec3(u(rng), u(rng), u(rng)).normalized() * s(rng);
      o.a = m - d, o.b = m + d;
    } else if (kind == 2) {
      o.kind = ConvexObstacle::Kind::box;
      o.a = m - 0.5 * Vec3(s(rng), s(rng), s(rng)), o.b = m + 0.5 * Vec3(s(rng), s(rng), s(rng));
    } else {
      o.kind = ConvexObstacle::Kind::triangle;
      o.a = m + 1.5 * Vec3(u(rng), u(rng), u(rng)), o.b = m + 1.5 * Vec3(u(rng), u(rng), u(rng));
      o.c = m + 1.5 * Vec3(u(rng), u(rng), u(rng));
    }
    c.p = 2.0 * Vec3(u(rng), u(rng), u(rng));
    c.R = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    out.push_back(c);
  }
  return out;
}

void gjk_bench(benchmark::State& state) {
  const std::vector<Case> all = cases(static_cast<int>(state.range(0)));
  const std::vector<Vec3> shape = body_shape();
  std::vector<Vec3> world(shape.size());
  std::size_t i = 0;
  for (auto _ : state) {
    const Case& c = all[i++ % all.size()];
    for (std::size_t l = 0; l < shape.size(); ++l) world[l] = c.p + c.R * shape[l];
    const auto body = [&](const Vec3& d) {
      std::size_t arg = 0;
      for (std::size_t l = 1; l < world.size(); ++l)
        if (d.dot(world[l]) > d.dot(world[arg])) arg = l;
      return world[arg];
    };
    // The check's own settings (frontend/map_check.cpp).
    const GjkResult g = gjk_distance(body, [&](const Vec3& d) { return c.solid.support(d); }, 1e-7, 200);
    benchmark::DoNotOptimize(g.lower);
  }
}

void fcl_bench(benchmark::State& state) {
  const std::vector<Case> all = cases(static_cast<int>(state.range(0)));
  fcl::CollisionObjectd body(fcl_hull(body_shape()));
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> solids;
  for (const Case& c : all) {
    fcl::Transform3d T;
    auto g = fcl_geometry(c.solid, T);
    solids.push_back(std::make_unique<fcl::CollisionObjectd>(g, T));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % all.size();
    body.setTransform(fcl_pose(all[k].p, all[k].R));
    body.computeAABB();
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(&body, solids[k].get(), request, result);
    benchmark::DoNotOptimize(result.min_distance);
  }
}

const bool registered = [] {
  for (int kind : {0, 1, 2, 3}) {
    benchmark::RegisterBenchmark("distance/gjk", gjk_bench)->Arg(kind);
    benchmark::RegisterBenchmark("distance/fcl", fcl_bench)->Arg(kind);
  }
  return true;
}();

}  // namespace
}  // namespace omnitraj::bench
