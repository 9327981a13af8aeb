// Ceres' GradientProblemSolver (L-BFGS direction, Wolfe line search) behind our Solver
// interface, on the unconstrained (penalty) form of the problem. Logging is silent.
//
// Mapping: max_iterations -> max_num_iterations (Ceres' default is only 50); time_limit ->
// max_solver_time_in_seconds; memory -> max_lbfgs_rank; wolfe_c1/c2 and max_line_search ->
// the line search's sufficient decrease, curvature and step-size iteration limits;
// gradient_tolerance and function_tolerance -> Ceres' own (absolute |g|_inf, relative |df|/f),
// and our own tests (SolverOptions' definitions) run in an IterationCallback together with
// the user callback. A non-finite value is an evaluation failure for Ceres, whose line search
// then contracts the step. Ceres' internal glog warnings are held back while it runs.
#pragma once

#include <string>

#include "solvers/solver.hpp"

namespace omnitraj {

class CeresLbfgsSolver final : public Solver {
 public:
  std::string name() const override { return "ceres_lbfgs"; }
  SolverSummary solve(Objective& f, VecX& x, const SolverOptions& options) override;
};

}  // namespace omnitraj
