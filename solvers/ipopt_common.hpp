// What the two Ipopt backends (ipopt, ipopt_constrained) share: the one process-wide lock,
// the NLP that connects Ipopt to a TrackedObjective, the options both set, the result codes'
// names and statuses, and so one solve from start to summary.
//
// The lock: Ipopt 3.11 calls MUMPS, whose sequential build is not thread-safe, without a lock
// of its own. So every Ipopt solve in the process, whichever backend runs it, holds the one
// mutex in ipopt_common.cpp for the whole solve. It is taken before the tracker starts its
// clock, so the wait is not part of time_limit.
#pragma once

#include <string>

#include "solvers/solver.hpp"

namespace omnitraj {

// One Ipopt solve from x, under the lock: f alone (the penalty form: unscaled, our gradient
// and function tests) or f with its constraints (gradient-based scaling, Ipopt's own
// convergence, the best point feasible first). The summary is complete and x holds the best
// point. `name` heads the message.
SolverSummary solve_with_ipopt(const std::string& name, Objective& f, VecX& x,
                               const SolverOptions& options);
SolverSummary solve_with_ipopt(const std::string& name, ConstrainedObjective& f, VecX& x,
                               const SolverOptions& options);

}  // namespace omnitraj
