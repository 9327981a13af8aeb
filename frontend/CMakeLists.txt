# The front end: from a map of obstacles to a corridor problem (maps, occupancy grid, path
# search, corridor generation, the obstacle check of a trajectory, mesh export).
omnitraj_layer(frontend DEPENDS core math problem io)
