# Penalty terms as functions of one sampled state.
omnitraj_layer(penalties DEPENDS core math state)
