#include "solvers/nlopt_backend.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <nlopt.hpp>

#include "solvers/nlopt_common.hpp"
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
    tracked.end_iteration(x, f, tracked.last_gradient_norm(), ConvergenceTests::gradient_only);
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

}  // namespace

SolverSummary NloptSolver::solve(Objective& f, VecX& x, const SolverOptions& options) {
  SolverSummary summary;
  TrackedObjective tracked(f, options);
  if (!prepare_run(name_, tracked, x, options, summary)) return summary;

  const unsigned n = static_cast<unsigned>(tracked.dimension());
  std::string error;
  const nlopt::result code = run_guarded(
      [&] {
        nlopt::opt opt(to_nlopt(algorithm_), n);
        Context context{tracked, &opt, nlopt_scale(tracked, x, algorithm_)};
        opt.set_min_objective(&objective, &context);
        opt.set_ftol_rel(options.function_tolerance);
        opt.set_ftol_abs(options.function_tolerance * context.scale);
        if (std::isfinite(options.time_limit)) opt.set_maxtime(options.time_limit);
        opt.set_maxeval(max_evaluations(options));
        if (algorithm_ != NloptAlgorithm::mma) opt.set_vector_storage(options.memory);
        std::vector<double> xv(x.data(), x.data() + x.size());
        double f_opt = 0.0;
        return opt.optimize(xv, f_opt);
      },
      &error);
  tracked.finish(summary, x);  // rethrows an exception from the objective
  fill_summary(summary, name_, tracked, code, error, algorithm_ != NloptAlgorithm::mma);
  return summary;
}

}  // namespace omnitraj
