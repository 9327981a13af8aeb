# Rigid-body simulation of a planned flight.
omnitraj_layer(sim DEPENDS state attitude problem)
