# Checks that share no code with the evaluation: the independent dense check of a trajectory
# file and the gradient checker (headers only; installed for plugin authors).
omnitraj_layer(verify DEPENDS math attitude penalties plugins problem planner io)
