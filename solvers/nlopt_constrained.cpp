#include "solvers/nlopt_constrained.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <new>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "solvers/nlopt_backend.hpp"
#include "solvers/tracked_constrained.hpp"

namespace omnitraj {

namespace {

double rejected_cost(double best) {
  return (std::isfinite(best) ? best : 0.0) + 1e6 * std::max(1.0, std::abs(best));
}

struct Context {
  ConstrainedTracker& tracked;
  const ConstrainedObjective& f;
  nlopt::opt* opt;
  std::vector<double> jacobian;  // the sparse entries, scattered into NLopt's dense rows
};

void after_evaluation(Context& ctx, const double* x) {
  ConstrainedTracker& t = ctx.tracked;
  if (t.last_judged()) t.end_iteration(x, t.last_cost(), t.last_violation());
  if (!t.should_stop() && t.time_up()) t.request_stop(StopReason::time_limit);
  if (t.should_stop()) ctx.opt->force_stop();
}

double objective(unsigned n, const double* x, double* grad, void* data) {
  Context& ctx = *static_cast<Context*>(data);
  ConstrainedTracker& t = ctx.tracked;
  if (t.should_stop()) {
    ctx.opt->force_stop();
    if (grad) std::fill(grad, grad + n, 0.0);
    return rejected_cost(t.best_cost());
  }
  double f = t.cost(x, grad);
  if (!std::isfinite(f)) {
    f = rejected_cost(t.best_cost());
    if (grad) std::fill(grad, grad + n, 0.0);
  }
  after_evaluation(ctx, x);
  return f;
}

void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                 void* data) {
  Context& ctx = *static_cast<Context*>(data);
  ConstrainedTracker& t = ctx.tracked;
  bool ok = !t.should_stop() && t.constraints(x, result, grad ? ctx.jacobian.data() : nullptr);
  if (!ok) {
    std::fill(result, result + m, 1e6);
    if (grad) std::fill(grad, grad + static_cast<size_t>(m) * n, 0.0);
    if (t.should_stop()) ctx.opt->force_stop();
    return;
  }
  if (grad) {
    std::fill(grad, grad + static_cast<size_t>(m) * n, 0.0);
    const auto& start = ctx.f.jacobian_row_start();
    const auto& cols = ctx.f.jacobian_columns();
    for (unsigned r = 0; r < m; ++r)
      for (int e = start[r]; e < start[r + 1]; ++e)
        grad[static_cast<size_t>(r) * n + cols[e]] = ctx.jacobian[e];
  }
  after_evaluation(ctx, x);
}

// A plain Objective as a problem with no constraints.
class WithoutConstraints final : public ConstrainedObjective {
 public:
  explicit WithoutConstraints(Objective& f) : f_(f), start_(1, 0) {}
  int dimension() const override { return f_.dimension(); }
  double evaluate(const VecX& x, VecX& g) override { return f_.evaluate(x, g); }
  int constraint_count() const override { return 0; }
  const std::vector<int>& jacobian_row_start() const override { return start_; }
  const std::vector<int>& jacobian_columns() const override { return columns_; }
  bool constraints(const VecX&, VecX&, double*) override { return true; }

 private:
  Objective& f_;
  std::vector<int> start_, columns_;
};

SolverStatus status_of_result(nlopt::result code) {
  switch (code) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED: return SolverStatus::converged;
    case nlopt::MAXEVAL_REACHED: return SolverStatus::max_iterations;
    case nlopt::MAXTIME_REACHED: return SolverStatus::time_limit;
    case nlopt::ROUNDOFF_LIMITED: return SolverStatus::line_search_failed;
    default: return SolverStatus::failed;
  }
}

}  // namespace

SolverSummary NloptSlsqpSolver::solve(Objective& f, VecX& x, const SolverOptions& options) {
  if (auto* constrained = dynamic_cast<ConstrainedObjective*>(&f))
    return solve_constrained(*constrained, x, options);
  WithoutConstraints plain(f);
  return solve_constrained(plain, x, options);
}

SolverSummary NloptSlsqpSolver::solve_constrained(ConstrainedObjective& f, VecX& x,
                                                        const SolverOptions& options) {
  SolverSummary summary;
  ConstrainedTracker tracked(f, options);
  if (!prepare_constrained_run(name(), tracked, x, options, summary)) return summary;

  const unsigned n = static_cast<unsigned>(tracked.dimension());
  const unsigned m = static_cast<unsigned>(tracked.constraint_count());
  nlopt::result code = nlopt::FAILURE;
  std::string error;
  try {
    nlopt::opt opt(nlopt::LD_SLSQP, n);
    Context context{tracked, f, &opt, std::vector<double>(f.jacobian_columns().size())};
    opt.set_min_objective(&objective, &context);
    if (m > 0)
      opt.add_inequality_mconstraint(&constraints, &context,
                                     std::vector<double>(m, f.constraint_tolerance()));
    opt.set_ftol_rel(options.function_tolerance);
    opt.set_ftol_abs(options.function_tolerance);
    if (std::isfinite(options.time_limit)) opt.set_maxtime(options.time_limit);
    const long long max_eval = static_cast<long long>(options.max_iterations) *
                               (static_cast<long long>(options.max_line_search) + 1);
    opt.set_maxeval(static_cast<int>(std::min<long long>(max_eval, INT_MAX)));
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
  tracked.finish(summary, x);

  const StopReason reason = tracked.stop_reason();
  summary.status = reason != StopReason::none ? status_of(reason) : status_of_result(code);
  summary.raw_code = static_cast<int>(code);
  summary.message = fmt::format("{}: NLopt {} ({}), {} constraints", name(),
                                nlopt_result_to_string(static_cast<nlopt_result>(code)),
                                static_cast<int>(code), m);
  if (reason != StopReason::none) summary.message += std::string(": ") + describe(reason);
  if (!error.empty()) summary.message += ": " + error;
  tracked.vet_progress(summary);
  tracked.vet_feasibility(summary);
  return summary;
}

}  // namespace omnitraj
