# The sampled state that attitude maps, terms and the trajectory share, and the vehicle with
# its actuators (rotor layout and allocation, state/actuators.hpp).
omnitraj_layer(state DEPENDS core)
