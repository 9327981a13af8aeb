// Our own limited-memory BFGS (Nocedal & Wright, Numerical Optimization, 2nd ed., ch. 3 and 7):
// two-loop recursion over the last `memory` curvature pairs, and a line search that enforces
// the strong Wolfe conditions by bracketing and zoom with safeguarded cubic interpolation.
//
// Behaviour worth knowing when reading a Summary:
//  - x always comes back as the point with the lowest finite cost seen, whatever the status;
//    summary.final_cost is exactly f at that x.
//  - Trial points where f or its gradient is not finite are treated as "too far": the line
//    search backs off toward the last finite point. If every trial of a line search is non-finite
//    the status is `non_finite`; otherwise a line search that finds no Wolfe point within
//    `max_line_search` trials (after one retry along steepest descent) is `line_search_failed`,
//    never `converged`.
//  - The time limit is also checked before each trial evaluation, so a slow objective overruns
//    it by at most one evaluation.
//  - The callback runs after every accepted step; the accepted point is the last point that was
//    evaluated before the call. IterationInfo::step is |x_{k+1} - x_k|_2.
//  - raw_code is static_cast<int>(status).
//  - After set-up (history of `memory` pairs and a few work vectors of dimension n), an iteration
//    does no heap allocation.
#pragma once

#include <string>

#include "solvers/solver.hpp"

namespace omnitraj {

class LbfgsSolver final : public Solver {
 public:
  std::string name() const override { return "lbfgs"; }
  SolverSummary solve(Objective& f, VecX& x, const SolverOptions& options) override;
};

}  // namespace omnitraj
