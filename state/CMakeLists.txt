# The sampled state that attitude maps, terms and the trajectory share (headers only).
omnitraj_layer(state DEPENDS core)
