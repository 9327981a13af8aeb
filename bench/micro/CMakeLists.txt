# The Google Benchmark microbenchmarks (bench/README.md).
find_package(benchmark REQUIRED)
add_executable(omnitraj-microbench microbench.cpp minco_bench.cpp objective_bench.cpp
               frontend_bench.cpp pool_bench.cpp distance_bench.cpp world_grid_bench.cpp)
target_link_libraries(omnitraj-microbench PRIVATE omnitraj benchmark::benchmark fcl)
