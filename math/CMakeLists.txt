# Numerical building blocks: MINCO, convex polytopes, the decision maps.
omnitraj_layer(math DEPENDS core)
