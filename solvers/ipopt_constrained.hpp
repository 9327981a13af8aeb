// Ipopt on the hard-constrained form: min f(x) s.t. c(x) <= 0 with the problem's sparse
// Jacobian and a limited-memory quasi-Newton Hessian of the Lagrangian (so only f, grad f, c
// and dc/dx are needed). Ipopt prints nothing.
//
// Mapping: max_iterations -> max_iter; gradient_tolerance -> tol (Ipopt's scaled KKT error;
// the objective is gradient-scaled, so this is relative), constraint_tolerance() ->
// constr_viol_tol; time_limit -> max_cpu_time as a backstop, the wall-clock limit and the
// callback are checked every iteration (IterationInfo::gradient_norm is Ipopt's dual
// infeasibility). The returned x is the best point by feasibility first, then cost; a run that
// ends without a feasible point says so, and is `failed` when Ipopt claimed convergence.
//
// Through solve(): a ConstrainedObjective is solved with its constraints; a plain Objective
// (no constraints) is exactly the `ipopt` backend, with its message prefixed. Solves hold the
// one Ipopt lock (solvers/ipopt_common.hpp), shared with `ipopt`.
#pragma once

#include <string>

#include "solvers/solver.hpp"

namespace omnitraj {

class IpoptConstrainedSolver final : public ConstrainedSolver {
 public:
  std::string name() const override { return "ipopt_constrained"; }
  SolverSummary solve_constrained(ConstrainedObjective& f, VecX& x,
                                  const SolverOptions& options) override;

 protected:
  SolverSummary solve_without_constraints(Objective& f, VecX& x,
                                          const SolverOptions& options) override;
};

}  // namespace omnitraj
