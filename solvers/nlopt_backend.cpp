#include "solvers/nlopt_backend.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <new>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "solvers/tracked_objective.hpp"

namespace omnitraj {

namespace {

nlopt::algorithm to_nlopt(NloptAlgorithm algorithm) {
  switch (algorithm) {
    case NloptAlgorithm::lbfgs: return nlopt::LD_LBFGS;
    case NloptAlgorithm::tnewton: return nlopt::LD_TNEWTON_PRECOND_RESTART;
    case NloptAlgorithm::mma: return nlopt::LD_MMA;
  }
  return nlopt::LD_LBFGS;
}

// A cost high enough above the best one that any line search or MMA's conservativeness test
// rejects the point, yet finite so that NLopt's interpolation stays finite.
double rejected_cost(double best) { return best + 1e6 * std::max(1.0, std::abs(best)); }

struct Context {
  TrackedObjective& tracked;
  nlopt::opt* opt;
  double scale;  // NLopt sees scale * f and scale * grad f
};

// Asks NLopt to stop without disturbing the current evaluation: throwing nlopt::forced_stop
// instead would hand NLopt HUGE_VAL, which makes its Luksan codes report FAILURE.
double objective(unsigned n, const double* x, double* grad, void* data) {
  auto& [tracked, opt, scale] = *static_cast<Context*>(data);
  if (tracked.should_stop()) {  // NLopt is winding down: no more evaluations or iterations
    opt->force_stop();
    if (grad) std::fill(grad, grad + n, 0.0);
    return scale * rejected_cost(tracked.best_cost());
  }
  double f = tracked.evaluate(x, grad);
  if (!std::isfinite(f)) {
    f = rejected_cost(tracked.best_cost());
    if (grad) std::fill(grad, grad + n, 0.0);
  } else if (tracked.last_improved()) {
    tracked.end_iteration(x, f, tracked.last_gradient_norm(), false);
  }
  if (!tracked.should_stop() && tracked.time_up()) tracked.request_stop(StopReason::time_limit);
  if (tracked.should_stop()) opt->force_stop();
  if (grad && scale != 1.0)
    for (unsigned i = 0; i < n; ++i) grad[i] *= scale;
  return scale * f;
}

// Luksan's LBFGS and TNEWTON try the step -grad f first and then halve it at most ten times:
// from a start with |grad f| ~ 1e6 (the scenario problems' penalties) every trial lands in
// overflow and the run ends with FAILURE before its first iteration. Scaling the function so
// that |grad f(x0)|_2 = 1 makes the first trial step one unit long; the method is otherwise
// invariant to the scale (ftol_rel is relative; ftol_abs is scaled alike). MMA keeps scale 1.
double nlopt_scale(TrackedObjective& tracked, const VecX& x0, NloptAlgorithm algorithm) {
  if (algorithm == NloptAlgorithm::mma) return 1.0;
  std::vector<double> g(static_cast<size_t>(x0.size()));
  tracked.evaluate(x0.data(), g.data());  // cached: the start was just evaluated
  const double norm = Eigen::Map<const VecX>(g.data(), x0.size()).norm();
  return std::isfinite(norm) && norm > 1.0 ? 1.0 / norm : 1.0;
}

SolverStatus status_of_result(nlopt::result code, NloptAlgorithm algorithm) {
  switch (code) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED: return SolverStatus::converged;
    case nlopt::MAXEVAL_REACHED: return SolverStatus::max_iterations;
    case nlopt::MAXTIME_REACHED: return SolverStatus::time_limit;
    case nlopt::ROUNDOFF_LIMITED: return SolverStatus::line_search_failed;
    // The Luksan codes (LBFGS, TNEWTON) return the generic FAILURE for each of their
    // negative termination codes, i.e. when no descent step can be found any more.
    case nlopt::FAILURE:
      return algorithm == NloptAlgorithm::mma ? SolverStatus::failed
                                              : SolverStatus::line_search_failed;
    default: return SolverStatus::failed;  // INVALID_ARGS, OUT_OF_MEMORY, FORCED_STOP
  }
}

}  // namespace

SolverSummary NloptSolver::solve(Objective& f, VecX& x, const SolverOptions& options) {
  SolverSummary summary;
  TrackedObjective tracked(f, options);
  if (!prepare_run(name_, tracked, x, options, summary)) return summary;

  const unsigned n = static_cast<unsigned>(tracked.dimension());
  nlopt::result code = nlopt::FAILURE;
  std::string error;
  try {
    nlopt::opt opt(to_nlopt(algorithm_), n);
    Context context{tracked, &opt, nlopt_scale(tracked, x, algorithm_)};
    opt.set_min_objective(&objective, &context);
    opt.set_ftol_rel(options.function_tolerance);
    opt.set_ftol_abs(options.function_tolerance * context.scale);
    if (std::isfinite(options.time_limit)) opt.set_maxtime(options.time_limit);
    const long long max_eval = static_cast<long long>(options.max_iterations) *
                               (static_cast<long long>(options.max_line_search) + 1);
    opt.set_maxeval(static_cast<int>(std::min<long long>(max_eval, INT_MAX)));
    if (algorithm_ != NloptAlgorithm::mma) opt.set_vector_storage(options.memory);

    std::vector<double> xv(x.data(), x.data() + x.size());
    double f_opt = 0.0;
    code = opt.optimize(xv, f_opt);
  } catch (const nlopt::roundoff_limited&) {
    code = nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    code = nlopt::FORCED_STOP;
  } catch (const std::bad_alloc&) {
    code = nlopt::OUT_OF_MEMORY;
  } catch (const std::invalid_argument& e) {
    code = nlopt::INVALID_ARGS;
    error = e.what();
  } catch (const std::runtime_error& e) {
    code = nlopt::FAILURE;
    error = e.what();
  }
  tracked.finish(summary, x);  // rethrows an exception from the objective

  const StopReason reason = tracked.stop_reason();
  summary.status =
      reason != StopReason::none ? status_of(reason) : status_of_result(code, algorithm_);
  summary.raw_code = static_cast<int>(code);
  summary.message = fmt::format("{}: NLopt {} ({})", name_,
                                nlopt_result_to_string(static_cast<nlopt_result>(code)),
                                static_cast<int>(code));
  if (reason != StopReason::none) summary.message += std::string(": ") + describe(reason);
  if (!error.empty()) summary.message += ": " + error;
  tracked.vet_convergence(summary);
  return summary;
}

}  // namespace omnitraj
