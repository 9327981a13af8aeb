// The solvers backed by external libraries (NLopt, Ipopt, Ceres), each optional at configure
// time (OMNITRAJ_WITH_NLOPT, _IPOPT, _CERES; cmake/omnitrajOptionalDeps.cmake).
#pragma once

#include "solvers/solver.hpp"

namespace omnitraj {

// Adds nlopt_lbfgs, nlopt_tnewton, nlopt_mma, ipopt and ceres_lbfgs (penalty form) and
// ipopt_constrained and nlopt_slsqp_constrained (hard-constrained form), those of the
// libraries built in; the others are left out of the registry (Registry::add_left_out), so
// that asking for one says it is not built in. Like Registry::add, it throws if one of these
// names is already registered (so call it once per registry).
void register_external_solvers(SolverRegistry& registry);

}  // namespace omnitraj
