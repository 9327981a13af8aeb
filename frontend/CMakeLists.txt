# The front end: from a map of obstacles to a corridor problem (maps, occupancy grid, path
# search, corridor generation, the obstacle check of a trajectory, mesh export).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
omnitraj_module(omnitraj_frontend ${sources})
