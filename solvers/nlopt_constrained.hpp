// NLopt's SLSQP (Kraft's sequential least-squares quadratic programming with a dense BFGS
// Hessian, NLOPT_LD_SLSQP) on the hard-constrained form, with every c_k(x) <= 0 as one vector
// constraint (nlopt_add_inequality_mconstraint). NLopt takes that Jacobian dense (m x n); the
// sparse pattern is scattered into it.
//
// Why SLSQP and not MMA or CCSAQ, NLopt's other methods with inequality constraints: their
// dual subproblem has one variable per constraint, and with the ~9000 constraints of the slot
// problem at 16 samples per piece neither finished its first iteration in 10 s, while SLSQP
// (whose subproblem has the n variables) makes steady progress. Its QP is dense in m x n,
// though: an iteration costs O(m n^2), some 0.1-1 s on the scenario problems.
//
// NLopt has no per-iteration hook and SLSQP asks for gradients at every point, so an
// "iteration" here is one evaluation of f and c at a new point (SLSQP's line search seldom
// needs more than one per iteration): the callback (IterationInfo::gradient_norm is that
// point's largest constraint violation), max_iterations and the time limit are checked there.
// The function test is NLopt's ftol (relative and absolute, both function_tolerance). A point
// where the cost or a constraint is not finite is shown to NLopt as a very high cost with a
// zero gradient and violated constraints. The returned x is the best point by feasibility
// first, then cost.
//
// Through solve(): a ConstrainedObjective is solved with its constraints; a plain Objective
// is solved without any (SLSQP is then a BFGS method), with the same tracker rules as a
// constrained run (NLopt's ftol decides convergence).
#pragma once

#include <string>

#include "solvers/solver.hpp"

namespace omnitraj {

class NloptSlsqpSolver final : public ConstrainedSolver {
 public:
  std::string name() const override { return "nlopt_slsqp_constrained"; }
  SolverSummary solve_constrained(ConstrainedObjective& f, VecX& x,
                                  const SolverOptions& options) override;

 protected:
  SolverSummary solve_without_constraints(Objective& f, VecX& x,
                                          const SolverOptions& options) override;
};

}  // namespace omnitraj
