// The bookkeeping of the constrained backends around a ConstrainedObjective, the counterpart
// of TrackedObjective: counting evaluations, caching f and c (backends ask for values,
// gradients and Jacobians in separate calls), keeping the best point, our common stopping
// rules and the user's callback.
//
// Best point: a point is judged once both f and c are known there. A feasible point
// (max_k c_k <= constraint_tolerance) beats an infeasible one; among feasible points the lower
// f wins, among infeasible ones the smaller violation.
#pragma once

#include <chrono>
#include <exception>
#include <string>
#include <vector>

#include "solvers/solver.hpp"
#include "solvers/tracked_objective.hpp"

namespace omnitraj {

class ConstrainedTracker {
 public:
  ConstrainedTracker(ConstrainedObjective& f, const SolverOptions& options);

  int dimension() const { return n_; }
  int constraint_count() const { return m_; }
  int nonzeros() const { return nnz_; }
  double tolerance() const { return tolerance_; }

  // Evaluates f and c at x0. False when either is not finite there.
  bool start(const VecX& x0);

  // f(x), and grad f(x) into g when g is not null (NaN when undefined or after an exception).
  double cost(const double* x, double* g);
  // c(x) into c and the Jacobian's entries into jacobian when not null. False when not
  // finite (or after an exception).
  bool constraints(const double* x, double* c, double* jacobian);

  // Once per backend iteration at iterate x: the callback, then max_iterations and
  // time_limit. False when the run must stop.
  bool end_iteration(const double* x, double f, double optimality);
  // Whether the last cost/constraints call completed a point (both f and c known at a new
  // x), and whether that point is the new best.
  bool last_judged() const { return last_judged_; }
  bool last_improved() const { return last_improved_; }
  double last_violation() const { return last_violation_; }  // of the last judged point

  void request_stop(StopReason reason) {
    if (reason_ == StopReason::none) reason_ = reason;
  }
  bool should_stop() const { return reason_ != StopReason::none; }
  StopReason stop_reason() const { return reason_; }
  double elapsed_s() const;
  bool time_up() const { return elapsed_s() >= options_.time_limit; }

  int iterations() const { return iterations_; }
  int evaluations() const { return evaluations_; }
  double best_cost() const { return best_f_; }
  double best_violation() const { return best_violation_; }  // max(0, max_k c_k)
  bool best_feasible() const { return best_violation_ <= tolerance_; }
  double last_cost() const { return f_cache_f_; }
  double violation_of(const double* c) const;

  // Counts, time, costs; x = best point; rethrows an exception from f or c.
  void finish(SolverSummary& summary, VecX& x) const;
  // Reports an infeasible best point: status failed unless the run was cut short (limits,
  // callback), and the message gives the violation. Call after setting status.
  void vet_feasibility(SolverSummary& summary) const;
  // A backend's "converged" when no point ever beat the start (and, without constraints, the
  // start fails the gradient test) is not convergence: status line_search_failed.
  void vet_progress(SolverSummary& summary) const;

 private:
  void consider(const VecX& x);  // both f and c known at x

  ConstrainedObjective& f_;
  const SolverOptions& options_;
  int n_, m_, nnz_;
  double tolerance_;
  std::chrono::steady_clock::time_point t0_;

  VecX x_buf_, g_buf_, c_buf_;
  std::vector<double> jac_buf_;
  // Caches: the last point f was evaluated at (with or without gradient), and c.
  VecX f_cache_x_, f_cache_g_;
  double f_cache_f_ = 0.0;
  bool f_cache_valid_ = false;
  VecX c_cache_x_, c_cache_c_;
  std::vector<double> c_cache_jac_;
  bool c_cache_valid_ = false, c_cache_has_jac_ = false, c_cache_ok_ = false;

  VecX best_x_;
  double best_f_, best_violation_;
  double initial_cost_;
  bool last_improved_ = false, last_judged_ = false;
  double last_violation_ = 0.0;
  int improvements_ = 0;            // new best points, the start included
  bool start_stationary_ = false;   // without constraints: x0 passes the gradient test
  int evaluations_ = 0;
  int iterations_ = 0;
  VecX previous_iterate_;
  StopReason reason_ = StopReason::none;
  std::exception_ptr error_;
};

// The prologue of a constrained run (options, dimension, f and c at x0, zero iterations).
// False, with the summary complete and x unchanged, when the backend must not start.
bool prepare_constrained_run(const std::string& solver_name, ConstrainedTracker& tracked,
                             VecX& x, const SolverOptions& options, SolverSummary& summary);

}  // namespace omnitraj
