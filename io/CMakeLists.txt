# JSON files: reading with one clear error, atomic writing.
omnitraj_layer(io DEPENDS core math attitude penalties solvers plugins problem planner)
