# The problem: its statement (spec, built-in scenarios), the model, the initial guess, the
# penalty objective and its chain rule, the hard-constrained form, the trajectory and its check.
omnitraj_layer(problem DEPENDS core math state attitude penalties solvers)
