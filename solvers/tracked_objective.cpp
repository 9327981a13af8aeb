#include "solvers/tracked_objective.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omnitraj {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TrackedObjective::TrackedObjective(Objective& f, const SolverOptions& options)
    : f_(f),
      options_(options),
      n_(f.dimension()),
      t0_(std::chrono::steady_clock::now()),
      x_buf_(VecX::Zero(n_)),
      g_buf_(VecX::Zero(n_)),
      cache_x_(VecX::Zero(n_)),
      cache_g_(VecX::Zero(n_)),
      best_x_(VecX::Zero(n_)),
      best_f_(kInf),
      initial_cost_(kNaN),
      previous_iterate_(VecX::Zero(n_)),
      history_(static_cast<size_t>(std::max(options.past, 0)) + 1, kNaN) {}

double TrackedObjective::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

bool TrackedObjective::start(const VecX& x0) {
  best_x_ = x0;  // returned unchanged if f(x0) is not finite
  previous_iterate_ = x0;
  initial_cost_ = evaluate(x0.data(), nullptr);
  history_[0] = initial_cost_;
  start_stationary_ = std::isfinite(initial_cost_) &&
                      last_g_inf_ <= options_.gradient_tolerance *
                                         std::max(1.0, x0.lpNorm<Eigen::Infinity>());
  return std::isfinite(initial_cost_);
}

double TrackedObjective::evaluate(const double* x, double* g) {
  last_improved_ = false;
  if (cache_valid_ && std::equal(x, x + n_, cache_x_.data())) {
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

  if (std::isfinite(f) && f < best_f_) {
    best_x_ = x_buf_;
    best_f_ = f;
    last_improved_ = true;
  }
  if (g) std::copy(g_buf_.data(), g_buf_.data() + n_, g);
  return f;
}

bool TrackedObjective::end_iteration(const double* x_ptr, double f, double g_inf,
                                     bool test_function_decrease) {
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
  if (g_inf <= options_.gradient_tolerance * std::max(1.0, x_inf)) {
    request_stop(StopReason::gradient_tolerance);
  } else if (test_function_decrease && past > 0 && iterations_ >= past &&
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
  if (summary.status != SolverStatus::converged || best_f_ < initial_cost_ || start_stationary_)
    return;
  summary.status = SolverStatus::line_search_failed;
  summary.message += "; but no decrease from a non-stationary start, so not converged";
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
    summary.message = solver_name + ": the objective is not finite at the start";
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
