# Solver comparisons and robustness: the bench runner, the robustness cases; the
# microbenchmarks (micro/) link the whole library.
# OMPL's own planner beside ours (bench/ompl_reference.cpp) only with OMPL.
if(OMNITRAJ_WITH_OMPL)
  omnitraj_layer(bench DEPENDS core math problem planner io verify frontend)
else()
  omnitraj_layer(bench DEPENDS core math problem planner io verify frontend
                 LEAVE_OUT ompl_reference.cpp)
endif()
if(OMNITRAJ_BUILD_BENCH)
  add_subdirectory(micro)
endif()
