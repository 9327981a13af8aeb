// worlds/grid_mesh/<kind> against worlds/cloud_route/<kind> and worlds/grid_cloud/<kind>: the
// occupancy grid of a mesh world (the generator's, seed 1; 0.2 m cells, clearance 0.6 m, the
// front end's defaults) built from its triangles, against the route a mesh had to take
// before: its surfaces sampled into a cloud (points 0.05 m apart, half the voxel), voxelised
// into boxes (0.1 m) and rasterised (cloud_route: all three; grid_cloud: the grid of the
// voxelised map alone). Kinds: 0 rooms, 1 shaft, 2 warehouse, 3 thin_walls.
#include <benchmark/benchmark.h>

#include "frontend/mesh_worlds.hpp"
#include "frontend/occupancy_grid.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/point_cloud.hpp"

namespace omnitraj::bench {
namespace {

const char* kKinds[] = {"rooms", "shaft", "warehouse", "thin_walls"};

// Points on every triangle, about `spacing` apart (a barycentric grid per triangle).
std::vector<Vec3> sample_surface(const TriangleMesh& m, double spacing) {
  std::vector<Vec3> out;
  for (const auto& f : m.faces) {
    const Vec3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &c = m.vertices[f[2]];
    const int n = std::max(1, static_cast<int>(std::ceil(std::max({(b - a).norm(), (c - a).norm(),
                                                                   (c - b).norm()}) / spacing)));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        out.push_back(a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n));
  }
  return out;
}

void grid_mesh(benchmark::State& state) {
  const MeshWorld w = make_world(kKinds[state.range(0)], 1);
  const FrontendOptions o;
  for (auto _ : state) {
    OccupancyGrid g(w.map, o.resolution, o.clearance);
    benchmark::DoNotOptimize(g.cells());
  }
  state.counters["triangles"] = static_cast<double>(w.map.mesh.faces.size());
}

ObstacleMap cloud_map(const MeshWorld& w, const std::vector<Vec3>& points) {
  CloudMapOptions c;
  c.voxel = 0.1;
  c.lo = w.map.lo, c.hi = w.map.hi;
  return map_from_points(points, c);
}

void cloud_route(benchmark::State& state) {
  const MeshWorld w = make_world(kKinds[state.range(0)], 1);
  const FrontendOptions o;
  std::size_t points = 0, boxes = 0;
  for (auto _ : state) {
    const std::vector<Vec3> cloud = sample_surface(w.map.mesh, 0.05);
    const ObstacleMap m = cloud_map(w, cloud);
    OccupancyGrid g(m, o.resolution, o.clearance);
    benchmark::DoNotOptimize(g.cells());
    points = cloud.size(), boxes = m.boxes.size();
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["boxes"] = static_cast<double>(boxes);
}

void grid_cloud(benchmark::State& state) {
  const MeshWorld w = make_world(kKinds[state.range(0)], 1);
  const FrontendOptions o;
  const ObstacleMap m = cloud_map(w, sample_surface(w.map.mesh, 0.05));
  for (auto _ : state) {
    OccupancyGrid g(m, o.resolution, o.clearance);
    benchmark::DoNotOptimize(g.cells());
  }
  state.counters["boxes"] = static_cast<double>(m.boxes.size());
}

const bool registered = [] {
  for (int k : {0, 1, 2, 3}) {
    benchmark::RegisterBenchmark("worlds/grid_mesh", grid_mesh)->Arg(k)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("worlds/cloud_route", cloud_route)->Arg(k)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("worlds/grid_cloud", grid_cloud)->Arg(k)->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
}  // namespace omnitraj::bench
