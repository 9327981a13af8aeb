# Solver comparisons and robustness: the bench runner, the robustness cases; the
# microbenchmarks (micro/) link the whole library.
omnitraj_layer(bench DEPENDS core math problem planner io verify frontend)
if(OMNITRAJ_BUILD_BENCH)
  add_subdirectory(micro)
endif()
