// What the NLopt backends (nlopt_lbfgs, nlopt_tnewton, nlopt_mma, nlopt_slsqp_constrained)
// share: how a failed trial point is shown to NLopt, the evaluation backstop, one optimize call
// with NLopt's exceptions turned into its result codes, and the summary from those codes.
#pragma once

#include <functional>
#include <string>

#include <nlopt.hpp>

#include "solvers/solver.hpp"
#include "solvers/tracked_objective.hpp"

namespace omnitraj {

// A cost high enough above the best one that any line search, MMA's conservativeness test or
// SLSQP rejects the point, yet finite so that NLopt's interpolation stays finite.
double rejected_cost(double best);

// maxeval = max_iterations * (max_line_search + 1), a backstop (capped at INT_MAX).
int max_evaluations(const SolverOptions& options);

// Runs `optimize` (which sets NLopt up and calls optimize) and turns NLopt's exceptions into
// its result codes; `error` gets the text of an invalid-argument or runtime error.
nlopt::result run_guarded(const std::function<nlopt::result()>& optimize, std::string* error);

// After tracked.finish: status (the tracker's stop reason first, else NLopt's code), raw_code,
// the message ("<name>: NLopt <code> (<n>)", the constraint count with constraints, the stop
// reason, the error) and the tracker's vetting. `failure_means_no_descent`: FAILURE is
// line_search_failed (Luksan's LBFGS and TNEWTON return it when no descent step is left),
// otherwise failed.
void fill_summary(SolverSummary& summary, const std::string& name,
                  const TrackedObjective& tracked, nlopt::result code, const std::string& error,
                  bool failure_means_no_descent);

}  // namespace omnitraj
