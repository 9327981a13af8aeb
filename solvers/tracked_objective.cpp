#include "solvers/tracked_objective.hpp"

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

TrackedObjective::TrackedObjective(Objective& f, const SolverOptions& options)
    : f_(f),
      c_(nullptr),
      options_(options),
      n_(f.dimension()),
      m_(0),
      nnz_(0),
      tolerance_(0.0),  // every point is feasible: its violation is 0
      t0_(std::chrono::steady_clock::now()),
      x_buf_(VecX::Zero(n_)),
      g_buf_(VecX::Zero(n_)),
      cache_x_(VecX::Zero(n_)),
      cache_g_(VecX::Zero(n_)),
      best_x_(VecX::Zero(n_)),
      best_f_(kInf),
      best_violation_(kInf),
      initial_cost_(kNaN),
      previous_iterate_(VecX::Zero(n_)),
      history_(static_cast<size_t>(std::max(options.past, 0)) + 1, kNaN) {}

TrackedObjective::TrackedObjective(ConstrainedObjective& f, const SolverOptions& options)
    : TrackedObjective(static_cast<Objective&>(f), options) {
  c_ = &f;
  m_ = f.constraint_count();
  nnz_ = static_cast<int>(f.jacobian_columns().size());
  tolerance_ = f.constraint_tolerance();
  c_buf_ = VecX::Zero(m_);
  jac_buf_.assign(static_cast<size_t>(nnz_), 0.0);
  c_cache_x_ = VecX::Zero(n_);
  c_cache_c_ = VecX::Zero(m_);
  c_cache_jac_.assign(static_cast<size_t>(nnz_), 0.0);
}

double TrackedObjective::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

double TrackedObjective::violation_of(const double* c) const {
  double v = 0.0;
  for (int k = 0; k < m_; ++k) v = std::max(v, c[k]);
  return v;
}

bool TrackedObjective::start(const VecX& x0) {
  best_x_ = x0;  // returned unchanged if the start is not finite
  previous_iterate_ = x0;
  initial_cost_ = evaluate(x0.data(), nullptr);
  history_[0] = initial_cost_;
  bool c_ok = true;
  if (c_) {
    VecX c0(m_);
    c_ok = constraints(x0.data(), c0.data(), nullptr);
  }
  // With constraints (m > 0) a small gradient of f says nothing about optimality.
  start_stationary_ = m_ == 0 && std::isfinite(initial_cost_) &&
                      last_g_inf_ <= options_.gradient_tolerance *
                                         std::max(1.0, x0.lpNorm<Eigen::Infinity>());
  return std::isfinite(initial_cost_) && c_ok;
}

double TrackedObjective::evaluate(const double* x, double* g) {
  last_improved_ = last_judged_ = false;
  if (cache_valid_ && same(x, cache_x_)) {
    if (g) std::copy(cache_g_.data(), cache_g_.data() + n_, g);
    return cache_f_;
  }
  if (error_) {  // the run is over; spare the objective further calls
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
  // A finite value with a non-finite gradient is as useless to a gradient method as a NaN
  // value, so the whole point counts as a failed trial.
  if (std::isfinite(f) && !g_buf_.allFinite()) f = kNaN;
  last_g_inf_ = std::isfinite(f) ? g_buf_.lpNorm<Eigen::Infinity>() : kNaN;

  cache_x_ = x_buf_;
  cache_g_ = g_buf_;
  cache_f_ = f;
  cache_valid_ = true;

  if (m_ == 0) {  // nothing else to wait for
    c_cache_ok_ = true;
    consider(cache_x_);
  } else if (c_cache_valid_ && c_cache_x_ == cache_x_) {
    consider(cache_x_);
  }
  if (g) std::copy(g_buf_.data(), g_buf_.data() + n_, g);
  return f;
}

bool TrackedObjective::constraints(const double* x, double* c, double* jacobian) {
  last_improved_ = last_judged_ = false;
  if (!c_) return true;  // nothing to evaluate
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
    ok = c_->constraints(x_buf_, c_buf_, jacobian ? jac_buf_.data() : nullptr);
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
  if (!had_values && cache_valid_ && cache_x_ == c_cache_x_) consider(c_cache_x_);
  std::copy(c_buf_.data(), c_buf_.data() + m_, c);
  if (jacobian) std::copy(jac_buf_.begin(), jac_buf_.end(), jacobian);
  return ok;
}

void TrackedObjective::consider(const VecX& x) {
  const double f = cache_f_;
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

bool TrackedObjective::end_iteration(const double* x_ptr, double f, double g_inf,
                                     ConvergenceTests tests) {
  if (should_stop()) return false;  // already stopping: no further iteration or callback
  const Eigen::Map<const VecX> x(x_ptr, n_);
  const double step = (x - previous_iterate_).norm();
  previous_iterate_ = x;
  ++iterations_;
  const int slots = static_cast<int>(history_.size());
  history_[static_cast<size_t>(iterations_ % slots)] = f;

  if (options_.callback) {
    IterationInfo info;
    info.iteration = iterations_;
    info.evaluations = evaluations_;
    info.cost = f;
    info.gradient_norm = g_inf;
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

  const double x_inf = x.lpNorm<Eigen::Infinity>();
  const int past = options_.past;
  if (tests != ConvergenceTests::backends &&
      g_inf <= options_.gradient_tolerance * std::max(1.0, x_inf)) {
    request_stop(StopReason::gradient_tolerance);
  } else if (tests == ConvergenceTests::ours && past > 0 && iterations_ >= past &&
             history_[static_cast<size_t>((iterations_ - past) % slots)] - f <=
                 options_.function_tolerance * std::max(1.0, std::abs(f))) {
    request_stop(StopReason::function_tolerance);
  } else if (iterations_ >= options_.max_iterations) {
    request_stop(StopReason::max_iterations);
  } else if (time_up()) {
    request_stop(StopReason::time_limit);
  }
  return !should_stop();
}

void TrackedObjective::finish(SolverSummary& summary, VecX& x) const {
  summary.iterations = iterations_;
  summary.evaluations = evaluations_;
  summary.time_ms = 1e3 * elapsed_s();
  summary.initial_cost = initial_cost_;
  summary.final_cost = std::isfinite(best_f_) ? best_f_ : initial_cost_;
  x = best_x_;
  if (error_) std::rethrow_exception(error_);
}

void TrackedObjective::vet_convergence(SolverSummary& summary) const {
  // The start is the first improvement; a second one is any progress at all.
  if (summary.status != SolverStatus::converged || improvements_ > 1 || start_stationary_)
    return;
  summary.status = SolverStatus::line_search_failed;
  summary.message += c_ ? "; but no point improved on the start, so not converged"
                        : "; but no decrease from a non-stationary start, so not converged";
}

void TrackedObjective::vet_feasibility(SolverSummary& summary) const {
  if (!c_ || best_feasible()) return;
  summary.message += fmt::format(
      "; no feasible point: largest constraint value {:.3g} (tolerance {:.3g})", best_violation_,
      tolerance_);
  if (summary.status == SolverStatus::converged) summary.status = SolverStatus::failed;
}

bool prepare_run(const std::string& solver_name, TrackedObjective& tracked, VecX& x,
                 const SolverOptions& options, SolverSummary& summary) {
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
    summary.message = solver_name + (tracked.constrained()
                                         ? ": the cost or a constraint is not finite at the start"
                                         : ": the objective is not finite at the start");
  } else if (tracked.dimension() == 0) {
    summary.status = SolverStatus::converged;
    summary.message = solver_name + ": no variables, nothing to optimise";
  } else {
    summary.status = SolverStatus::max_iterations;
    summary.message = solver_name + ": max_iterations is 0, the backend was not run";
  }
  return false;
}

SolverStatus status_of(StopReason reason) {
  switch (reason) {
    case StopReason::callback: return SolverStatus::stopped;
    case StopReason::gradient_tolerance:
    case StopReason::function_tolerance: return SolverStatus::converged;
    case StopReason::max_iterations: return SolverStatus::max_iterations;
    case StopReason::time_limit: return SolverStatus::time_limit;
    case StopReason::error:
    case StopReason::none: break;
  }
  return SolverStatus::failed;
}

const char* describe(StopReason reason) {
  switch (reason) {
    case StopReason::none: return "";
    case StopReason::callback: return "stopped by the iteration callback";
    case StopReason::gradient_tolerance: return "gradient tolerance reached";
    case StopReason::function_tolerance: return "function tolerance reached";
    case StopReason::max_iterations: return "iteration limit reached";
    case StopReason::time_limit: return "time limit reached";
    case StopReason::error: return "the objective or the callback threw";
  }
  return "";
}

}  // namespace omnitraj
