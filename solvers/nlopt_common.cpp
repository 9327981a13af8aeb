#include "solvers/nlopt_common.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <new>
#include <stdexcept>

#include <fmt/format.h>

namespace omnitraj {

double rejected_cost(double best) {
  return (std::isfinite(best) ? best : 0.0) + 1e6 * std::max(1.0, std::abs(best));
}

int max_evaluations(const SolverOptions& options) {
  const long long max_eval = static_cast<long long>(options.max_iterations) *
                             (static_cast<long long>(options.max_line_search) + 1);
  return static_cast<int>(std::min<long long>(max_eval, INT_MAX));
}

nlopt::result run_guarded(const std::function<nlopt::result()>& optimize, std::string* error) {
  try {
    return optimize();
  } catch (const nlopt::roundoff_limited&) {
    return nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    return nlopt::FORCED_STOP;
  } catch (const std::bad_alloc&) {
    return nlopt::OUT_OF_MEMORY;
  } catch (const std::invalid_argument& e) {
    *error = e.what();
    return nlopt::INVALID_ARGS;
  } catch (const std::runtime_error& e) {
    *error = e.what();
    return nlopt::FAILURE;
  }
}

namespace {
SolverStatus status_of_result(nlopt::result code, bool failure_means_no_descent) {
  switch (code) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED: return SolverStatus::converged;
    case nlopt::MAXEVAL_REACHED: return SolverStatus::max_iterations;
    case nlopt::MAXTIME_REACHED: return SolverStatus::time_limit;
    case nlopt::ROUNDOFF_LIMITED: return SolverStatus::line_search_failed;
    case nlopt::FAILURE:
      return failure_means_no_descent ? SolverStatus::line_search_failed : SolverStatus::failed;
    default: return SolverStatus::failed;  // INVALID_ARGS, OUT_OF_MEMORY, FORCED_STOP
  }
}
}  // namespace

void fill_summary(SolverSummary& summary, const std::string& name,
                  const TrackedObjective& tracked, nlopt::result code, const std::string& error,
                  bool failure_means_no_descent) {
  const StopReason reason = tracked.stop_reason();
  summary.status = reason != StopReason::none ? status_of(reason)
                                              : status_of_result(code, failure_means_no_descent);
  summary.raw_code = static_cast<int>(code);
  summary.message = fmt::format("{}: NLopt {} ({})", name,
                                nlopt_result_to_string(static_cast<nlopt_result>(code)),
                                static_cast<int>(code));
  if (tracked.constrained())
    summary.message += fmt::format(", {} constraints", tracked.constraint_count());
  if (reason != StopReason::none) summary.message += std::string(": ") + describe(reason);
  if (!error.empty()) summary.message += ": " + error;
  tracked.vet_convergence(summary);
  tracked.vet_feasibility(summary);  // nothing to say without constraints
}

}  // namespace omnitraj
