// Ipopt (interior point, here with no constraints or bounds: a filter line-search Newton
// method) behind our Solver interface, on the unconstrained (penalty) form of the problem.
// The Hessian is Ipopt's limited-memory quasi-Newton approximation (memory = history), so
// only f and grad f are needed. Ipopt writes nothing: no console journal, print_level 0.
//
// Mapping: max_iterations -> max_iter; gradient_tolerance -> tol and dual_inf_tol (objective
// scaling off, so they are |grad f|_inf in the problem's own units); time_limit -> the
// max_cpu_time backstop, and the wall-clock limit itself is checked every iteration. Our
// gradient and function tests (SolverOptions' definitions) run in intermediate_callback, with
// the user callback. A non-finite value is reported to Ipopt as an evaluation error, which
// makes its line search cut the step back.
//
// Costs: Ipopt 3.11 with MUMPS spends about 2 ms of CPU per iteration on its own bookkeeping
// (mostly MUMPS), whatever n, so it only pays off when evaluations are expensive. Solves are
// serialised process-wide, together with ipopt_constrained's under one lock
// (solvers/ipopt_common.hpp), because MUMPS' sequential build is not thread-safe.
#pragma once

#include <string>

#include "solvers/solver.hpp"

namespace omnitraj {

class IpoptSolver final : public Solver {
 public:
  std::string name() const override { return "ipopt"; }
  SolverSummary solve(Objective& f, VecX& x, const SolverOptions& options) override;
};

}  // namespace omnitraj
