#include "solvers/ipopt_constrained.hpp"

#include "solvers/ipopt_backend.hpp"
#include "solvers/ipopt_common.hpp"

namespace omnitraj {

SolverSummary IpoptConstrainedSolver::solve_without_constraints(Objective& f, VecX& x,
                                                                const SolverOptions& options) {
  SolverSummary summary = IpoptSolver().solve(f, x, options);
  summary.message = "ipopt_constrained (no constraints, as ipopt): " + summary.message;
  return summary;
}

SolverSummary IpoptConstrainedSolver::solve_constrained(ConstrainedObjective& f, VecX& x,
                                                        const SolverOptions& options) {
  return solve_with_ipopt(name(), f, x, options);
}

}  // namespace omnitraj
