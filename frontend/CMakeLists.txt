# The front end: from a map of obstacles to a corridor problem (maps, occupancy grid, path
# search, corridor generation, the obstacle check of a trajectory, mesh export).
omnitraj_layer(frontend DEPENDS core math problem io)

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
