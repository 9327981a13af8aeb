# The front end: from a map of obstacles to a corridor problem (maps, occupancy grid, path
# search, corridor generation, the obstacle check of a trajectory, mesh export).
# The SE(3) search is OMPL's (OMNITRAJ_WITH_OMPL, cmake/omnitrajOptionalDeps.cmake).
if(OMNITRAJ_WITH_OMPL)
  omnitraj_layer(frontend DEPENDS core math problem io)
else()
  omnitraj_layer(frontend DEPENDS core math problem io LEAVE_OUT se3_search.cpp se3_planners.cpp)
endif()

# The world's libraries (Debian: liboctomap-dev libfcl-dev): OctoMaps through liboctomap, the
# obstacle check against a mesh through FCL. (Meshes are read in io/, hulls made in math/.)
find_package(octomap REQUIRED)
find_package(fcl REQUIRED)
# One target with them, so that the shared library (made of every layer's objects) links
# them as well (as omnitraj_solver_deps does for the backends).
add_library(omnitraj_frontend_deps INTERFACE)
target_link_libraries(omnitraj_frontend_deps INTERFACE ${OCTOMAP_LIBRARIES} fcl)
target_include_directories(omnitraj_frontend_deps SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(omnitraj_frontend PUBLIC omnitraj_frontend_deps)
if(OMNITRAJ_WITH_OMPL)
  # OMPL's config gives variables, not a target. Its list also names Boost's development
  # libraries, which libompl.so itself links (and Debian's libompl-dev does not install): the
  # first entry, libompl, is all we link.
  list(GET OMPL_LIBRARIES 0 omnitraj_ompl_library)
  target_link_libraries(omnitraj_frontend_deps INTERFACE ${omnitraj_ompl_library})
  target_include_directories(omnitraj_frontend_deps SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
endif()
