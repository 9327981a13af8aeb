# Numerical building blocks with no dependency on the rest of omnitraj.
set(math_sources minco.cpp polytope.cpp waypoint_map.cpp)
list(TRANSFORM math_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(existing_math "")
foreach(f ${math_sources})
  if(EXISTS ${f})
    list(APPEND existing_math ${f})
  endif()
endforeach()
omnitraj_module(omnitraj_math ${existing_math})

# The problem, the objective's chain rule, the planner and the trajectory.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM sources ${math_sources})
omnitraj_module(omnitraj_core ${sources})
