# The foundations: vector types, errors, the registry and a term's parameters (headers only).
omnitraj_layer(core)
