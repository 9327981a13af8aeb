#include "solvers/ceres_backend.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/iteration_callback.h>
#include <fmt/format.h>
#include <glog/logging.h>

#include "solvers/tracked_objective.hpp"

namespace omnitraj {

namespace {

class TrackedFunction final : public ceres::FirstOrderFunction {
 public:
  explicit TrackedFunction(TrackedObjective& tracked) : tracked_(tracked) {}
  // Ceres' interface is const; the bookkeeping lives in the tracker.
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    *cost = tracked_.evaluate(x, gradient);
    return std::isfinite(*cost);  // false: Ceres treats the point as a failed step
  }
  int NumParameters() const override { return tracked_.dimension(); }

 private:
  TrackedObjective& tracked_;
};

// With update_state_every_iteration, `parameters` holds the current iterate when called.
class TrackedCallback final : public ceres::IterationCallback {
 public:
  TrackedCallback(TrackedObjective& tracked, const double* parameters)
      : tracked_(tracked), parameters_(parameters) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    // Iteration 0 is the starting point, not an iteration.
    const bool go_on = s.iteration == 0 ? !tracked_.should_stop()
                                        : tracked_.end_iteration(parameters_, s.cost,
                                                                 s.gradient_max_norm,
                                                                 ConvergenceTests::ours);
    if (go_on) return ceres::SOLVER_CONTINUE;
    return tracked_.stop_reason() == StopReason::error ? ceres::SOLVER_ABORT
                                                       : ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }

 private:
  TrackedObjective& tracked_;
  const double* parameters_;
};

// logging_type = SILENT only quiets the minimiser's progress; Ceres' internals still LOG
// warnings through glog (e.g. from line-search interpolation). This raises glog's threshold
// to errors while any Ceres solve runs, and restores it when the last one ends.
class QuietGlog {
 public:
  QuietGlog() {
    std::lock_guard<std::mutex> lock(mutex());
    if (depth()++ == 0) {
      saved() = FLAGS_minloglevel;
      FLAGS_minloglevel = std::max(saved(), static_cast<int>(google::GLOG_ERROR));
    }
  }
  ~QuietGlog() {
    std::lock_guard<std::mutex> lock(mutex());
    if (--depth() == 0) FLAGS_minloglevel = saved();
  }
  QuietGlog(const QuietGlog&) = delete;
  QuietGlog& operator=(const QuietGlog&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static int& depth() {
    static int d = 0;
    return d;
  }
  static int& saved() {
    static int level = 0;
    return level;
  }
};

SolverStatus status_of_result(const ceres::GradientProblemSolver::Summary& s,
                              const SolverOptions& options) {
  switch (s.termination_type) {
    case ceres::CONVERGENCE: return SolverStatus::converged;
    case ceres::NO_CONVERGENCE:  // iteration or time limit; Ceres has one code for both
      return static_cast<int>(s.iterations.size()) - 1 >= options.max_iterations
                 ? SolverStatus::max_iterations
                 : SolverStatus::time_limit;
    // Having checked f(x0), what is left is a line search or direction failure.
    case ceres::FAILURE: return SolverStatus::line_search_failed;
    case ceres::USER_SUCCESS: return SolverStatus::stopped;
    case ceres::USER_FAILURE: return SolverStatus::failed;
  }
  return SolverStatus::failed;
}

}  // namespace

SolverSummary CeresLbfgsSolver::solve(Objective& f, VecX& x, const SolverOptions& options) {
  SolverSummary summary;
  TrackedObjective tracked(f, options);
  if (!prepare_run(name(), tracked, x, options, summary)) return summary;

  VecX parameters = x;  // Ceres' working copy; x receives the best point at the end
  TrackedCallback callback(tracked, parameters.data());

  ceres::GradientProblemSolver::Options ceres_options;
  ceres_options.line_search_direction_type = ceres::LBFGS;
  ceres_options.line_search_type = ceres::WOLFE;
  ceres_options.max_lbfgs_rank = options.memory;
  ceres_options.line_search_sufficient_function_decrease = options.wolfe_c1;
  ceres_options.line_search_sufficient_curvature_decrease = options.wolfe_c2;
  ceres_options.max_num_line_search_step_size_iterations = options.max_line_search;
  ceres_options.max_num_iterations = options.max_iterations;
  ceres_options.max_solver_time_in_seconds = std::min(options.time_limit, 1e9);
  // Ceres' own tests (cost change between two iterations, step size) would fire before ours
  // (decrease over the last `past` iterations) and stop it at a higher cost than the other
  // backends; switched off, the tracker's callback applies ours. Its gradient test is the
  // projected gradient without our max(1, |x|) scale, so ours fires first or together.
  ceres_options.gradient_tolerance = options.gradient_tolerance;
  ceres_options.function_tolerance = 0.0;
  ceres_options.parameter_tolerance = 0.0;
  ceres_options.logging_type = ceres::SILENT;
  ceres_options.minimizer_progress_to_stdout = false;
  ceres_options.update_state_every_iteration = true;
  ceres_options.callbacks.push_back(&callback);

  std::string invalid;
  ceres::GradientProblemSolver::Summary ceres_summary;
  const bool valid = ceres_options.IsValid(&invalid);
  if (valid) {
    ceres::GradientProblem problem(new TrackedFunction(tracked));  // takes ownership
    const QuietGlog quiet;
    ceres::Solve(ceres_options, problem, parameters.data(), &ceres_summary);
  }
  tracked.finish(summary, x);  // rethrows an exception from the objective

  const StopReason reason = tracked.stop_reason();
  summary.raw_code = static_cast<int>(ceres_summary.termination_type);
  if (!valid) {
    summary.status = SolverStatus::failed;
    summary.message = "ceres_lbfgs: invalid Ceres options: " + invalid;
    return summary;
  }
  summary.status =
      reason != StopReason::none ? status_of(reason) : status_of_result(ceres_summary, options);
  summary.message =
      fmt::format("ceres_lbfgs: Ceres {} ({}): {}",
                  ceres::TerminationTypeToString(ceres_summary.termination_type),
                  summary.raw_code, ceres_summary.message);
  if (reason != StopReason::none) summary.message += std::string("; ") + describe(reason);
  tracked.vet_convergence(summary);
  return summary;
}

}  // namespace omnitraj
