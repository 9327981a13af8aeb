// The bookkeeping every external backend needs around an Objective or a ConstrainedObjective:
// counting evaluations, caching the last point (backends ask for values, gradients and
// Jacobians in separate calls), keeping the best point seen across all evaluations, applying
// our common stopping rules (SolverOptions' definitions, not the backend's) and calling the
// user's iteration callback. The adapters in *_backend.cpp and *_constrained.cpp only translate
// between this and their library.
//
// Best point: a point is judged once both f and, with constraints, c are known there. A
// feasible point (max_k c_k <= constraint_tolerance) beats an infeasible one; among feasible
// points the lower f wins, among infeasible ones the smaller violation. Without constraints
// every finite point is feasible, so that is simply the lowest finite f.
#pragma once

#include <chrono>
#include <exception>
#include <string>
#include <vector>

#include "solvers/solver.hpp"

namespace omnitraj {

// Why the tracker asked the backend to stop (none: the backend stopped on its own).
enum class StopReason {
  none,
  callback,
  gradient_tolerance,
  function_tolerance,
  max_iterations,
  time_limit,
  error,
};

// Which of our convergence tests end_iteration applies (the callback, max_iterations and
// time_limit always apply).
enum class ConvergenceTests {
  ours,           // the gradient test and the decrease over the last `past` iterations
  gradient_only,  // the function test is the backend's own (NLopt's ftol)
  backends,       // both are the backend's own (the constrained form: |grad f| != 0 at a
                  // constrained minimum)
};

class TrackedObjective {
 public:
  // Without constraints.
  TrackedObjective(Objective& f, const SolverOptions& options);
  // With f's constraints (m may be 0; the run still counts as constrained for the messages
  // and the convergence tests its backend passes).
  TrackedObjective(ConstrainedObjective& f, const SolverOptions& options);

  bool constrained() const { return c_ != nullptr; }
  int dimension() const { return n_; }
  int constraint_count() const { return m_; }
  int nonzeros() const { return nnz_; }
  double tolerance() const { return tolerance_; }

  // Evaluates at the starting point (f, and c with constraints). False when either is not
  // finite: the backend is then not started (it would only fail in its own way).
  bool start(const VecX& x0);

  // f(x), writing grad f(x) into g when g is not null. Non-finite values are returned as
  // they are; each adapter presents them to its library as a failed trial point. The last
  // point is cached, so a backend asking for f and g separately costs one evaluation.
  // An exception from the objective is kept (rethrown by finish) and reported as NaN, and
  // from then on the objective is not called again.
  double evaluate(const double* x, double* g);
  // c(x) into c and the Jacobian's entries into jacobian when not null (constrained only).
  // False when not finite (or after an exception).
  bool constraints(const double* x, double* c, double* jacobian);

  // After evaluate or constraints: whether that call completed a point (both f and c known at
  // a new x) and whether that point is the new best; |grad f|_inf at the last point f was
  // evaluated at; the violation max(0, max_k c_k) of the last judged point.
  bool last_judged() const { return last_judged_; }
  bool last_improved() const { return last_improved_; }
  double last_gradient_norm() const { return last_g_inf_; }
  double last_violation() const { return last_violation_; }
  double last_cost() const { return cache_f_; }

  // Once per backend iteration, at its current iterate x with cost f and g_inf (what the
  // callback reports as IterationInfo::gradient_norm). Calls the user callback
  // (IterationInfo::step is |x - previous iterate|_2), then the tests chosen, max_iterations
  // and time_limit. False when the run must stop (at once if a stop was already requested);
  // stop_reason() says why.
  bool end_iteration(const double* x, double f, double g_inf, ConvergenceTests tests);

  void request_stop(StopReason reason) {
    if (reason_ == StopReason::none) reason_ = reason;
  }
  bool should_stop() const { return reason_ != StopReason::none; }
  StopReason stop_reason() const { return reason_; }
  double elapsed_s() const;
  bool time_up() const { return elapsed_s() >= options_.time_limit; }

  int iterations() const { return iterations_; }
  int evaluations() const { return evaluations_; }  // of f; constraint calls are not counted
  double initial_cost() const { return initial_cost_; }
  double best_cost() const { return best_f_; }
  double best_violation() const { return best_violation_; }
  bool best_feasible() const { return best_violation_ <= tolerance_; }
  double violation_of(const double* c) const;

  // Fills the common part of the summary (counts, time, initial and final cost), writes the
  // best point into x and rethrows an exception raised by the objective. Status, message and
  // raw_code are the adapter's.
  void finish(SolverSummary& summary, VecX& x) const;

  // A backend's "converged" when no point ever beat the start, from a start that fails the
  // gradient test (e.g. a wrong gradient, or a line search that never got going; with
  // constraints the start never passes it) is not convergence: the status becomes
  // line_search_failed and the message says so. Call after setting status.
  void vet_convergence(SolverSummary& summary) const;
  // With constraints: an infeasible best point makes `converged` `failed` (a run cut short by
  // a limit or the callback keeps its status) and the message gives the violation.
  void vet_feasibility(SolverSummary& summary) const;

 private:
  void consider(const VecX& x);  // f (and c) known at x: is it the new best?

  Objective& f_;
  ConstrainedObjective* c_;  // null without constraints
  const SolverOptions& options_;
  int n_, m_, nnz_;
  double tolerance_;
  std::chrono::steady_clock::time_point t0_;

  // Work buffers: the objective takes VecX; reused, never reallocated.
  VecX x_buf_, g_buf_, c_buf_;
  std::vector<double> jac_buf_;
  // The last point f was evaluated at (with its gradient), and the last one c was.
  VecX cache_x_, cache_g_;
  double cache_f_ = 0.0;
  bool cache_valid_ = false;
  VecX c_cache_x_, c_cache_c_;
  std::vector<double> c_cache_jac_;
  bool c_cache_valid_ = false, c_cache_has_jac_ = false, c_cache_ok_ = false;

  VecX best_x_;
  double best_f_, best_violation_;
  double initial_cost_;
  int improvements_ = 0;            // new best points, the start included
  bool start_stationary_ = false;   // without constraints: x0 passes the gradient test
  bool last_improved_ = false, last_judged_ = false;
  double last_g_inf_ = 0.0, last_violation_ = 0.0;

  int evaluations_ = 0;
  int iterations_ = 0;
  VecX previous_iterate_;
  std::vector<double> history_;  // cost at the last `past` + 1 iterations, ring buffer
  StopReason reason_ = StopReason::none;
  std::exception_ptr error_;
};

// The prologue every backend shares: checks the options and the dimension of x, evaluates
// the start and handles max_iterations == 0 and n == 0. Returns false, with the summary
// complete and x unchanged, when the backend must not be started.
bool prepare_run(const std::string& solver_name, TrackedObjective& tracked, VecX& x,
                 const SolverOptions& options, SolverSummary& summary);

// Common stopping reason -> status, and a few words for the message. `none` has no status of
// its own (the backend's result code decides).
SolverStatus status_of(StopReason reason);
const char* describe(StopReason reason);

}  // namespace omnitraj
