// The solvers backed by external libraries (NLopt, Ipopt, Ceres), all required dependencies.
#pragma once

#include "solvers/solver.hpp"

namespace omnitraj {

// Adds nlopt_lbfgs, nlopt_tnewton, nlopt_mma, ipopt and ceres_lbfgs (penalty form) and
// ipopt_constrained and nlopt_slsqp_constrained (hard-constrained form). Like Registry::add, it
// throws if one of these names is already registered (so call it once per registry).
void register_external_solvers(SolverRegistry& registry);

}  // namespace omnitraj
