#include "solvers/ipopt_backend.hpp"

#include "solvers/ipopt_common.hpp"

namespace omnitraj {

SolverSummary IpoptSolver::solve(Objective& f, VecX& x, const SolverOptions& options) {
  // Even a ConstrainedObjective is only its cost here: this backend is the penalty form's.
  return solve_with_ipopt(name(), f, x, options);
}

}  // namespace omnitraj
