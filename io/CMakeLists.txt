# JSON files: reading with one clear error, atomic writing.
omnitraj_layer(io DEPENDS core math state attitude penalties solvers plugins problem planner)
