#include "solvers/nlopt_constrained.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <nlopt.hpp>

#include "solvers/nlopt_common.hpp"
#include "solvers/tracked_objective.hpp"

namespace omnitraj {

namespace {

struct Context {
  TrackedObjective& tracked;
  const ConstrainedObjective& f;
  nlopt::opt* opt;
  std::vector<double> jacobian;  // the sparse entries, scattered into NLopt's dense rows
};

void after_evaluation(Context& ctx, const double* x) {
  TrackedObjective& t = ctx.tracked;
  // An iteration is an evaluation that completes a new point; convergence is NLopt's ftol.
  if (t.last_judged())
    t.end_iteration(x, t.last_cost(), t.last_violation(), ConvergenceTests::backends);
  if (!t.should_stop() && t.time_up()) t.request_stop(StopReason::time_limit);
  if (t.should_stop()) ctx.opt->force_stop();
}

double objective(unsigned n, const double* x, double* grad, void* data) {
  Context& ctx = *static_cast<Context*>(data);
  TrackedObjective& t = ctx.tracked;
  if (t.should_stop()) {
    ctx.opt->force_stop();
    if (grad) std::fill(grad, grad + n, 0.0);
    return rejected_cost(t.best_cost());
  }
  double f = t.evaluate(x, grad);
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
  TrackedObjective& t = ctx.tracked;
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

}  // namespace

SolverSummary NloptSlsqpSolver::solve_without_constraints(Objective& f, VecX& x,
                                                          const SolverOptions& options) {
  WithoutConstraints plain(f);
  return solve_constrained(plain, x, options);
}

SolverSummary NloptSlsqpSolver::solve_constrained(ConstrainedObjective& f, VecX& x,
                                                  const SolverOptions& options) {
  SolverSummary summary;
  TrackedObjective tracked(f, options);
  if (!prepare_run(name(), tracked, x, options, summary)) return summary;

  const unsigned n = static_cast<unsigned>(tracked.dimension());
  const unsigned m = static_cast<unsigned>(tracked.constraint_count());
  std::string error;
  const nlopt::result code = run_guarded(
      [&] {
        nlopt::opt opt(nlopt::LD_SLSQP, n);
        Context context{tracked, f, &opt, std::vector<double>(f.jacobian_columns().size())};
        opt.set_min_objective(&objective, &context);
        if (m > 0)
          opt.add_inequality_mconstraint(&constraints, &context,
                                         std::vector<double>(m, f.constraint_tolerance()));
        std::vector<double> xv(x.data(), x.data() + x.size());
        double f_opt = 0.0;
        // SLSQP's ftol compares successive costs: near a constrained minimum the cost can stop
        // falling while the last of the violation is still being removed, and NLopt then
        // reports FTOL_REACHED at an infeasible point. Such a run resumes from there with a
        // 100 times tighter ftol (twice at most), within what is left of the limits.
        double ftol = options.function_tolerance;
        for (int attempt = 0;; ++attempt) {
          opt.set_ftol_rel(ftol);
          opt.set_ftol_abs(ftol);
          if (std::isfinite(options.time_limit))
            opt.set_maxtime(std::max(1e-3, options.time_limit - tracked.elapsed_s()));
          opt.set_maxeval(std::max(1, max_evaluations(options) - tracked.evaluations()));
          const nlopt::result code = opt.optimize(xv, f_opt);
          if (code != nlopt::FTOL_REACHED || m == 0 || tracked.best_feasible() || attempt == 2 ||
              tracked.should_stop() || tracked.time_up() ||
              tracked.evaluations() >= max_evaluations(options))
            return code;
          ftol *= 1e-2;
        }
      },
      &error);
  tracked.finish(summary, x);  // rethrows an exception from the objective or the constraints
  fill_summary(summary, name(), tracked, code, error, /*failure_means_no_descent=*/false);
  return summary;
}

}  // namespace omnitraj
