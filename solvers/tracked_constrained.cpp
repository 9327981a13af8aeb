#include "solvers/tracked_constrained.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace omnitraj {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool same(const double* x, const VecX& y) { return std::equal(x, x + y.size(), y.data()); }
}  // namespace

ConstrainedTracker::ConstrainedTracker(ConstrainedObjective& f, const SolverOptions& options)
    : f_(f),
      options_(options),
      n_(f.dimension()),
      m_(f.constraint_count()),
      nnz_(static_cast<int>(f.jacobian_columns().size())),
      tolerance_(f.constraint_tolerance()),
      t0_(std::chrono::steady_clock::now()),
      x_buf_(VecX::Zero(n_)),
      g_buf_(VecX::Zero(n_)),
      c_buf_(VecX::Zero(m_)),
      jac_buf_(static_cast<size_t>(nnz_), 0.0),
      f_cache_x_(VecX::Zero(n_)),
      f_cache_g_(VecX::Zero(n_)),
      c_cache_x_(VecX::Zero(n_)),
      c_cache_c_(VecX::Zero(m_)),
      c_cache_jac_(static_cast<size_t>(nnz_), 0.0),
      best_x_(VecX::Zero(n_)),
      best_f_(kInf),
      best_violation_(kInf),
      initial_cost_(kNaN),
      previous_iterate_(VecX::Zero(n_)) {}

double ConstrainedTracker::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

double ConstrainedTracker::violation_of(const double* c) const {
  double v = 0.0;
  for (int k = 0; k < m_; ++k) v = std::max(v, c[k]);
  return v;
}

bool ConstrainedTracker::start(const VecX& x0) {
  best_x_ = x0;  // returned unchanged if the start is not finite
  previous_iterate_ = x0;
  initial_cost_ = cost(x0.data(), nullptr);
  const bool c_ok = constraints(x0.data(), c_buf_.data(), nullptr);
  start_stationary_ = m_ == 0 && std::isfinite(initial_cost_) &&
                      f_cache_g_.lpNorm<Eigen::Infinity>() <=
                          options_.gradient_tolerance * std::max(1.0, x0.lpNorm<Eigen::Infinity>());
  return std::isfinite(initial_cost_) && c_ok;
}

double ConstrainedTracker::cost(const double* x, double* g) {
  last_improved_ = last_judged_ = false;
  if (f_cache_valid_ && same(x, f_cache_x_)) {
    if (g) std::copy(f_cache_g_.data(), f_cache_g_.data() + n_, g);
    return f_cache_f_;
  }
  if (error_) {
    if (g) std::fill(g, g + n_, kNaN);
    return kNaN;
  }
  std::copy(x, x + n_, x_buf_.data());
  double f;
  try {
    f = f_.evaluate(x_buf_, g_buf_);
  } catch (...) {
    if (!error_) error_ = std::current_exception();
    request_stop(StopReason::error);
    f = kNaN;
  }
  ++evaluations_;
  if (std::isfinite(f) && !g_buf_.allFinite()) f = kNaN;
  f_cache_x_ = x_buf_;
  f_cache_g_ = g_buf_;
  f_cache_f_ = f;
  f_cache_valid_ = true;
  if (m_ == 0) {  // nothing else to wait for
    c_cache_ok_ = true;
    consider(f_cache_x_);
  } else if (c_cache_valid_ && c_cache_x_ == f_cache_x_) {
    consider(f_cache_x_);
  }
  if (g) std::copy(g_buf_.data(), g_buf_.data() + n_, g);
  return f;
}

bool ConstrainedTracker::constraints(const double* x, double* c, double* jacobian) {
  last_improved_ = last_judged_ = false;
  if (c_cache_valid_ && same(x, c_cache_x_) && (!jacobian || c_cache_has_jac_)) {
    std::copy(c_cache_c_.data(), c_cache_c_.data() + m_, c);
    if (jacobian) std::copy(c_cache_jac_.begin(), c_cache_jac_.end(), jacobian);
    return c_cache_ok_;
  }
  if (error_) {
    std::fill(c, c + m_, kNaN);
    return false;
  }
  std::copy(x, x + n_, x_buf_.data());
  bool ok;
  try {
    ok = f_.constraints(x_buf_, c_buf_, jacobian ? jac_buf_.data() : nullptr);
  } catch (...) {
    if (!error_) error_ = std::current_exception();
    request_stop(StopReason::error);
    ok = false;
  }
  ok = ok && c_buf_.allFinite();
  const bool had_values = c_cache_valid_ && c_cache_x_ == x_buf_;
  c_cache_x_ = x_buf_;
  c_cache_c_ = c_buf_;
  c_cache_has_jac_ = jacobian != nullptr;
  if (jacobian) c_cache_jac_ = jac_buf_;
  c_cache_ok_ = ok;
  c_cache_valid_ = true;
  // A point is judged once: asking again for the Jacobian does not make it new.
  if (!had_values && f_cache_valid_ && f_cache_x_ == c_cache_x_) consider(c_cache_x_);
  std::copy(c_buf_.data(), c_buf_.data() + m_, c);
  if (jacobian) std::copy(jac_buf_.begin(), jac_buf_.end(), jacobian);
  return ok;
}

void ConstrainedTracker::consider(const VecX& x) {
  const double f = f_cache_f_;
  if (!std::isfinite(f) || !c_cache_ok_) return;
  const double v = violation_of(c_cache_c_.data());
  last_judged_ = true;
  last_violation_ = v;
  const bool feasible = v <= tolerance_, best_feasible = best_violation_ <= tolerance_;
  bool better;
  if (feasible)
    better = !best_feasible || f < best_f_;
  else
    better = !best_feasible && (v < best_violation_ || (v == best_violation_ && f < best_f_));
  if (!better) return;
  best_x_ = x;
  best_f_ = f;
  best_violation_ = v;
  last_improved_ = true;
  ++improvements_;
}

bool ConstrainedTracker::end_iteration(const double* x_ptr, double f, double optimality) {
  if (should_stop()) return false;
  const Eigen::Map<const VecX> x(x_ptr, n_);
  const double step = (x - previous_iterate_).norm();
  previous_iterate_ = x;
  ++iterations_;
  if (options_.callback) {
    IterationInfo info;
    info.iteration = iterations_;
    info.evaluations = evaluations_;
    info.cost = f;
    info.gradient_norm = optimality;
    info.step = step;
    info.elapsed_s = elapsed_s();
    bool go_on = true;
    try {
      go_on = options_.callback(info);
    } catch (...) {
      if (!error_) error_ = std::current_exception();
      request_stop(StopReason::error);
    }
    if (!go_on) request_stop(StopReason::callback);
  }
  if (should_stop()) return false;
  if (iterations_ >= options_.max_iterations)
    request_stop(StopReason::max_iterations);
  else if (time_up())
    request_stop(StopReason::time_limit);
  return !should_stop();
}

void ConstrainedTracker::finish(SolverSummary& summary, VecX& x) const {
  summary.iterations = iterations_;
  summary.evaluations = evaluations_;
  summary.time_ms = 1e3 * elapsed_s();
  summary.initial_cost = initial_cost_;
  summary.final_cost = std::isfinite(best_f_) ? best_f_ : initial_cost_;
  x = best_x_;
  if (error_) std::rethrow_exception(error_);
}

void ConstrainedTracker::vet_feasibility(SolverSummary& summary) const {
  if (best_feasible()) return;
  summary.message += fmt::format("; no feasible point: largest constraint value {:.3g} (tolerance {:.3g})",
                                 best_violation_, tolerance_);
  if (summary.status == SolverStatus::converged) summary.status = SolverStatus::failed;
}

void ConstrainedTracker::vet_progress(SolverSummary& summary) const {
  if (summary.status != SolverStatus::converged || improvements_ > 1 || start_stationary_) return;
  summary.status = SolverStatus::line_search_failed;
  summary.message += "; but no point improved on the start, so not converged";
}

bool prepare_constrained_run(const std::string& solver_name, ConstrainedTracker& tracked,
                             VecX& x, const SolverOptions& options, SolverSummary& summary) {
  std::string why;
  if (!options.IsValid(&why)) {
    summary.status = SolverStatus::failed;
    summary.message = solver_name + ": invalid options: " + why;
    return false;
  }
  if (x.size() != tracked.dimension()) {
    summary.status = SolverStatus::failed;
    summary.message = solver_name + ": x has " + std::to_string(x.size()) +
                      " entries, the objective " + std::to_string(tracked.dimension());
    return false;
  }
  const bool finite = tracked.start(x);
  if (finite && options.max_iterations > 0 && tracked.dimension() > 0) return true;
  tracked.finish(summary, x);
  if (!finite) {
    summary.status = SolverStatus::non_finite;
    summary.message = solver_name + ": the cost or a constraint is not finite at the start";
  } else if (tracked.dimension() == 0) {
    summary.status = SolverStatus::converged;
    summary.message = solver_name + ": no variables, nothing to optimise";
  } else {
    summary.status = SolverStatus::max_iterations;
    summary.message = solver_name + ": max_iterations is 0, the backend was not run";
  }
  return false;
}

}  // namespace omnitraj
