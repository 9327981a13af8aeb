// The bookkeeping every external backend needs around an Objective: counting evaluations,
// keeping the best finite (x, f) seen across all of them, applying our common stopping rules
// (SolverOptions' definitions, not the backend's) and calling the user's iteration callback.
// The adapters in *_backend.cpp only translate between this and their library.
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

class TrackedObjective {
 public:
  TrackedObjective(Objective& f, const SolverOptions& options);

  int dimension() const { return n_; }

  // Evaluates at the starting point. False when f(x0) is not finite: the backend is then not
  // started (it would only fail in its own way).
  bool start(const VecX& x0);

  // f(x), writing grad f(x) into g when g is not null. Non-finite values are returned as
  // they are; each adapter presents them to its library as a failed trial point. The last
  // point is cached, so a backend asking for f and g separately costs one evaluation.
  // An exception from the objective is kept (rethrown by finish) and reported as NaN, and
  // from then on the objective is not called again.
  double evaluate(const double* x, double* g);

  // After evaluate (or start): whether that call lowered the best cost, and |grad f|_inf at
  // the last evaluated point.
  bool last_improved() const { return last_improved_; }
  double last_gradient_norm() const { return last_g_inf_; }

  // Once per backend iteration, at its current iterate x with cost f. Calls the user callback
  // (IterationInfo::step is |x - previous iterate|_2), then the common rules: gradient
  // tolerance, function tolerance (when test_function_decrease), max_iterations, time_limit.
  // False when the run must stop (at once if a stop was already requested); stop_reason()
  // says why.
  bool end_iteration(const double* x, double f, double g_inf, bool test_function_decrease);

  void request_stop(StopReason reason) {
    if (reason_ == StopReason::none) reason_ = reason;
  }
  bool should_stop() const { return reason_ != StopReason::none; }
  StopReason stop_reason() const { return reason_; }
  double elapsed_s() const;
  bool time_up() const { return elapsed_s() >= options_.time_limit; }

  int iterations() const { return iterations_; }
  int evaluations() const { return evaluations_; }
  double initial_cost() const { return initial_cost_; }
  double best_cost() const { return best_f_; }

  // Fills the common part of the summary (counts, time, initial and final cost), writes the
  // best point into x and rethrows an exception raised by the objective. Status, message and
  // raw_code are the adapter's.
  void finish(SolverSummary& summary, VecX& x) const;

  // A backend's "converged" without any decrease from a start that fails the gradient test
  // (e.g. a wrong gradient, or a line search that never got going) is not convergence: the
  // status becomes line_search_failed and the message says so. Call after setting status.
  void vet_convergence(SolverSummary& summary) const;

 private:
  Objective& f_;
  const SolverOptions& options_;
  int n_;
  std::chrono::steady_clock::time_point t0_;

  VecX x_buf_, g_buf_;         // the objective takes VecX; reused, never reallocated
  VecX cache_x_, cache_g_;     // last evaluated point
  double cache_f_ = 0.0;
  bool cache_valid_ = false;

  VecX best_x_;
  double best_f_;
  double initial_cost_;
  bool start_stationary_ = false;  // x0 passes the gradient test
  bool last_improved_ = false;
  double last_g_inf_ = 0.0;

  int evaluations_ = 0;
  int iterations_ = 0;
  VecX previous_iterate_;
  std::vector<double> history_;  // cost at the last `past` + 1 iterations, ring buffer
  StopReason reason_ = StopReason::none;
  std::exception_ptr error_;
};

// The prologue every backend shares: checks the options and the dimension of x, evaluates
// f(x0) and handles max_iterations == 0 and n == 0. Returns false, with the summary complete and x
// unchanged, when the backend must not be started.
bool prepare_run(const std::string& solver_name, TrackedObjective& tracked, VecX& x,
                 const SolverOptions& options, SolverSummary& summary);

// Common stopping reason -> status, and a few words for the message. `none` has no status of
// its own (the backend's result code decides).
SolverStatus status_of(StopReason reason);
const char* describe(StopReason reason);

}  // namespace omnitraj
