# Attitude maps: every derivative of R(sigma).
omnitraj_layer(attitude DEPENDS core)
