// NLopt's gradient-based local optimisers behind our Solver interface, on the unconstrained
// (penalty) form of the problem.
//
// NLopt has no per-iteration hook, so an "iteration" here is an evaluation that lowers the
// best cost so far (each accepted iterate is one; so may be an improving trial point). The
// callback, max_iterations and the gradient test run there, time_limit after every
// evaluation, and they stop NLopt through nlopt_force_stop. The function test is NLopt's own
// ftol (relative and absolute both set to function_tolerance, i.e. |df| <= tol * max(1, |f|)
// between NLopt's iterations), because improving probes (e.g. TNEWTON's finite-difference
// steps) would trip our `past` test early. maxeval = max_iterations * (max_line_search + 1)
// is a backstop.
//
// Result codes: SUCCESS/FTOL/XTOL -> converged, MAXEVAL -> max_iterations, MAXTIME ->
// time_limit, ROUNDOFF_LIMITED -> line_search_failed, and FAILURE -> line_search_failed for
// LBFGS/TNEWTON (Luksan's codes return it when no descent step is left), failed for MMA.
// A non-finite value is shown to NLopt as a very high cost with a zero gradient, which every
// NLopt line search treats as "step too long".
#pragma once

#include <string>

#include "solvers/solver.hpp"

namespace omnitraj {

enum class NloptAlgorithm {
  lbfgs,    // NLOPT_LD_LBFGS: Luksan's low-storage BFGS; memory = vector storage
  tnewton,  // NLOPT_LD_TNEWTON_PRECOND_RESTART: preconditioned truncated Newton; memory too
  mma,      // NLOPT_LD_MMA: Svanberg's method of moving asymptotes
};

class NloptSolver final : public Solver {
 public:
  NloptSolver(std::string name, NloptAlgorithm algorithm)
      : name_(std::move(name)), algorithm_(algorithm) {}
  std::string name() const override { return name_; }
  SolverSummary solve(Objective& f, VecX& x, const SolverOptions& options) override;

 private:
  std::string name_;
  NloptAlgorithm algorithm_;
};

}  // namespace omnitraj
