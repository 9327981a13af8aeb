// frontend/grid/<seed>, frontend/search/<seed> and frontend/search_jps/<seed>: the front end's
// two costly stages on the paper's map of that seed (50 x 50 x 6 m, 300 cylinders, 30 rings,
// 0.2 m cells, clearance 0.6 m, corner to corner as `omnitraj bench paper` runs them):
// rasterising the occupancy grid, and the path search with the line-of-sight shortening, by A*
// (search) and by jump point search (search_jps), with the pipeline's other search options.
// Counters: cells (of the grid); expanded (cells, or jump points, taken off the open list),
// scanned (cells the jumps stepped onto), length (m, of the grid path).
#include <benchmark/benchmark.h>

#include <fmt/format.h>

#include "frontend/occupancy_grid.hpp"
#include "frontend/path_search.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/random_map.hpp"

namespace omnitraj::bench {
namespace {

void grid_bench(benchmark::State& state) {
  const ObstacleMap map = paper_map(static_cast<std::uint64_t>(state.range(0)));
  const FrontendOptions o;
  std::size_t cells = 0;
  for (auto _ : state) {
    OccupancyGrid grid(map, o.resolution, o.clearance);
    benchmark::DoNotOptimize(grid.cells());
    cells = grid.cell_count();
  }
  state.counters["cells"] = static_cast<double>(cells);
}

void search_bench(benchmark::State& state, PathAlgorithm algorithm) {
  const ObstacleMap map = paper_map(static_cast<std::uint64_t>(state.range(0)));
  const FrontendOptions o;
  const OccupancyGrid grid(map, o.resolution, o.clearance);
  PathSearchOptions search = o.search;
  search.algorithm = algorithm;
  GridPath p;
  for (auto _ : state) {
    p = find_path(grid, *map.start, *map.goal, search);
    std::vector<Vec3> shortened = shorten_path(grid, p.points);
    benchmark::DoNotOptimize(shortened.data());
  }
  state.counters["expanded"] = static_cast<double>(p.expanded);
  state.counters["scanned"] = static_cast<double>(p.scanned);
  state.counters["length"] = p.length;
}

const bool registered = [] {
  for (int seed : {1, 2, 3}) {
    benchmark::RegisterBenchmark("frontend/grid", grid_bench)->Arg(seed)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("frontend/search", search_bench, PathAlgorithm::a_star)
        ->Arg(seed)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("frontend/search_jps", search_bench, PathAlgorithm::jump_point)
        ->Arg(seed)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
}  // namespace omnitraj::bench
