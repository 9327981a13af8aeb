# A receding-horizon flight in simulation (`omnitraj fly`): a hidden world revealed by a
# simulated range sensor into a local map, the front end and the replanner on that map, the
# rigid-body simulation flying the current plan.
omnitraj_layer(fly DEPENDS core planner frontend sim)
