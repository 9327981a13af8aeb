# The planner: from a problem to a checked result with any solver, and the failure diagnosis.
omnitraj_layer(planner DEPENDS core solvers plugins problem)
