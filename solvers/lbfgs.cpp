// L-BFGS from Nocedal & Wright (2nd ed.): Algorithm 7.4 (two-loop recursion) with the scaling
// (7.20), and Algorithms 3.5/3.6 (strong-Wolfe line search: bracketing, then zoom) with the
// cubic interpolation (3.59), safeguarded.
#include "solvers/lbfgs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

namespace omnitraj {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = std::numeric_limits<double>::epsilon();

// A pair is kept only when the angle between s and y is clearly below 90 degrees, so that the
// inverse-Hessian approximation stays positive definite despite rounding.
constexpr double kCurvatureEps = 1e-10;
// Zoom keeps its trial this far (as a fraction of the bracket) from either end, and the
// extrapolation grows the step between these multiples of the last increase.
constexpr double kZoomMargin = 0.1;
constexpr double kExtrapolateMin = 1.0;
constexpr double kExtrapolateMax = 4.0;

// Minimiser of the cubic matching phi and phi' at a and b (N&W eq. 3.59); NaN when the cubic
// has no local minimiser. Scaled by the largest term so that the square root cannot overflow.
double cubic_minimizer(double a, double fa, double da, double b, double fb, double db) {
  const double d1 = da + db - 3.0 * (fa - fb) / (a - b);
  const double scale = std::max({std::abs(d1), std::abs(da), std::abs(db)});
  if (!(scale > 0.0) || !std::isfinite(scale)) return kNaN;
  const double disc = (d1 / scale) * (d1 / scale) - (da / scale) * (db / scale);
  if (!(disc >= 0.0)) return kNaN;
  const double d2 = std::copysign(scale * std::sqrt(disc), b - a);
  const double denom = db - da + 2.0 * d2;
  if (denom == 0.0) return kNaN;
  return b - (b - a) * (db + d2 - d1) / denom;
}

double inf_norm(const VecX& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

// A point on the search line phi(alpha) = f(x + alpha d).
struct LinePoint {
  double alpha = 0.0;
  double f = 0.0;
  double slope = 0.0;  // phi'(alpha) = g(x + alpha d) . d
};

enum class SearchResult { accepted, failed, non_finite, time_limit };

// One call of solve(): the work vectors, the curvature history and the bookkeeping. Everything
// is sized in the constructor; iterate() allocates nothing.
class LbfgsRun {
 public:
  LbfgsRun(Objective& f, const SolverOptions& options, int n)
      : f_(f),
        o_(options),
        m_(options.memory),
        start_(Clock::now()),
        x_(n), g_(n), d_(n), x_trial_(n), g_trial_(n), x_best_(n), s_(n), y_(n),
        S_(n, m_), Y_(n, m_), rho_(m_), alpha_(m_),
        past_f_(std::max(options.past, 1)) {}

  SolverSummary run(VecX& x);

 private:
  double elapsed_s() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }
  bool out_of_time() const { return elapsed_s() >= o_.time_limit; }

  // Evaluates phi at alpha into x_trial_/g_trial_; false when f or g is not finite there.
  bool evaluate_trial(double alpha, LinePoint* p);
  SearchResult line_search(double alpha0, double f0, double slope0, LinePoint* accepted);
  SearchResult zoom(LinePoint lo, LinePoint hi, bool hi_finite, double f0, double slope0,
                    LinePoint* accepted);

  void compute_direction();  // d = -H g by the two-loop recursion
  void update_history();     // from x_ -> x_trial_, before they are swapped
  void clear_history() { count_ = 0; }

  Objective& f_;
  const SolverOptions& o_;
  const int m_;
  const Clock::time_point start_;

  VecX x_, g_, d_, x_trial_, g_trial_, x_best_, s_, y_;
  MatX S_, Y_;        // column i: pair i of a ring buffer of curvature pairs
  VecX rho_, alpha_;  // 1 / s'y per pair; scratch for the two-loop recursion
  int count_ = 0;     // pairs held
  int newest_ = -1;   // ring index of the newest pair
  double gamma_ = 1.0;
  VecX past_f_;  // ring buffer of the last `past` costs

  double best_f_ = kInf;
  int evaluations_ = 0;
  int trials_ = 0;            // in the current line search
  bool trial_finite_ = false;  // any finite trial in the current line search
};

bool LbfgsRun::evaluate_trial(double alpha, LinePoint* p) {
  x_trial_ = x_ + alpha * d_;
  const double value = f_.evaluate(x_trial_, g_trial_);
  ++evaluations_;
  ++trials_;
  p->alpha = alpha;
  p->f = value;
  if (!std::isfinite(value) || !g_trial_.allFinite()) return false;
  p->slope = g_trial_.dot(d_);
  trial_finite_ = true;
  if (value < best_f_) {
    best_f_ = value;
    x_best_ = x_trial_;
  }
  return true;
}

// N&W Algorithm 3.5. On `accepted`, x_trial_/g_trial_ hold the accepted point (it is always the
// last one evaluated).
SearchResult LbfgsRun::line_search(double alpha0, double f0, double slope0,
                                   LinePoint* accepted) {
  trials_ = 0;
  trial_finite_ = false;
  const double curvature_bound = -o_.wolfe_c2 * slope0;
  LinePoint prev{0.0, f0, slope0};
  double nonfinite_at = kInf;  // smallest step known to give a non-finite value
  double alpha = alpha0;
  LinePoint t;
  for (;;) {
    if (trials_ >= o_.max_line_search)
      return trial_finite_ ? SearchResult::failed : SearchResult::non_finite;
    if (out_of_time()) return SearchResult::time_limit;
    if (!evaluate_trial(alpha, &t)) {
      // Undefined there: back off halfway toward the last finite point.
      nonfinite_at = alpha;
      alpha = prev.alpha + 0.5 * (alpha - prev.alpha);
      continue;
    }
    if (t.f > f0 + o_.wolfe_c1 * alpha * slope0 || (prev.alpha > 0.0 && t.f >= prev.f))
      return zoom(prev, t, true, f0, slope0, accepted);
    if (std::abs(t.slope) <= curvature_bound) {
      *accepted = t;
      return SearchResult::accepted;
    }
    if (t.slope >= 0.0) return zoom(t, prev, true, f0, slope0, accepted);
    // Still going down with a steep slope: extrapolate, by the cubic when it says how far.
    const double grow = alpha - prev.alpha;
    const double lo = alpha + kExtrapolateMin * grow;
    const double hi = alpha + kExtrapolateMax * grow;
    double next = cubic_minimizer(prev.alpha, prev.f, prev.slope, alpha, t.f, t.slope);
    if (!(next >= lo && next <= hi)) next = hi;
    if (std::isfinite(nonfinite_at)) next = std::min(next, alpha + 0.5 * (nonfinite_at - alpha));
    prev = t;
    alpha = next;
  }
}

// N&W Algorithm 3.6. Invariants: lo satisfies sufficient decrease and has the lowest cost among
// such trials; lo.slope * (hi.alpha - lo.alpha) < 0. A non-finite trial becomes hi.
SearchResult LbfgsRun::zoom(LinePoint lo, LinePoint hi, bool hi_finite, double f0,
                            double slope0, LinePoint* accepted) {
  const double curvature_bound = -o_.wolfe_c2 * slope0;
  double width_1ago = kInf, width_2ago = kInf;
  LinePoint t;
  for (;;) {
    if (trials_ >= o_.max_line_search) return SearchResult::failed;
    if (out_of_time()) return SearchResult::time_limit;
    const double a = std::min(lo.alpha, hi.alpha);
    const double b = std::max(lo.alpha, hi.alpha);
    const double width = b - a;
    // A bracket at rounding level cannot produce a new point.
    if (width <= 4.0 * kEps * b) return SearchResult::failed;
    double alpha;
    if (!hi_finite || width > 0.5 * width_2ago) {
      // Nothing to interpolate, or the bracket is not shrinking fast enough: bisect.
      alpha = 0.5 * (lo.alpha + hi.alpha);
    } else {
      alpha = cubic_minimizer(lo.alpha, lo.f, lo.slope, hi.alpha, hi.f, hi.slope);
      if (!std::isfinite(alpha)) alpha = 0.5 * (lo.alpha + hi.alpha);
      alpha = std::clamp(alpha, a + kZoomMargin * width, b - kZoomMargin * width);
    }
    width_2ago = width_1ago;
    width_1ago = width;

    if (!evaluate_trial(alpha, &t)) {
      hi = t;
      hi_finite = false;
      continue;
    }
    if (t.f > f0 + o_.wolfe_c1 * alpha * slope0 || t.f >= lo.f) {
      hi = t;
      hi_finite = true;
      continue;
    }
    if (std::abs(t.slope) <= curvature_bound) {
      *accepted = t;
      return SearchResult::accepted;
    }
    if (t.slope * (hi.alpha - lo.alpha) >= 0.0) {
      hi = lo;
      hi_finite = true;
    }
    lo = t;
  }
}

// N&W Algorithm 7.4 with H0 = gamma I, gamma = s'y / y'y of the newest pair (7.20).
void LbfgsRun::compute_direction() {
  d_ = g_;
  for (int k = 0; k < count_; ++k) {  // newest to oldest
    const int i = (newest_ - k + m_) % m_;
    alpha_(i) = rho_(i) * S_.col(i).dot(d_);
    d_.noalias() -= alpha_(i) * Y_.col(i);
  }
  if (count_ > 0) d_ *= gamma_;
  for (int k = count_ - 1; k >= 0; --k) {  // oldest to newest
    const int i = (newest_ - k + m_) % m_;
    const double beta = rho_(i) * Y_.col(i).dot(d_);
    d_.noalias() += (alpha_(i) - beta) * S_.col(i);
  }
  d_ = -d_;
}

void LbfgsRun::update_history() {
  s_ = x_trial_ - x_;
  y_ = g_trial_ - g_;
  const double sy = s_.dot(y_);
  const double yy = y_.squaredNorm();
  if (!(sy > kCurvatureEps * s_.norm() * std::sqrt(yy))) return;  // skip: curvature not positive
  newest_ = (newest_ + 1) % m_;
  S_.col(newest_) = s_;
  Y_.col(newest_) = y_;
  rho_(newest_) = 1.0 / sy;
  gamma_ = sy / yy;
  count_ = std::min(count_ + 1, m_);
}

SolverSummary LbfgsRun::run(VecX& x_io) {
  SolverSummary summary;
  int iterations = 0;
  auto finish = [&](SolverStatus status, std::string message) {
    if (std::isfinite(best_f_)) x_io = x_best_;
    summary.status = status;
    summary.message = std::move(message);
    summary.iterations = iterations;
    summary.evaluations = evaluations_;
    summary.final_cost = std::isfinite(best_f_) ? best_f_ : summary.initial_cost;
    summary.raw_code = static_cast<int>(status);
    summary.time_ms = 1e3 * elapsed_s();
    return summary;
  };

  x_ = x_io;
  double fx = f_.evaluate(x_, g_);
  ++evaluations_;
  summary.initial_cost = fx;
  if (!std::isfinite(fx) || !g_.allFinite())
    return finish(SolverStatus::non_finite,
                  fmt::format("the objective is not finite at the initial point (cost {}, "
                              "gradient {}finite)",
                              fx, g_.allFinite() ? "" : "not "));
  best_f_ = fx;
  x_best_ = x_;

  auto gradient_small = [&](double gnorm) {
    return gnorm <= o_.gradient_tolerance * std::max(1.0, inf_norm(x_));
  };
  double gnorm = inf_norm(g_);
  if (gradient_small(gnorm))
    return finish(SolverStatus::converged,
                  fmt::format("the initial point is stationary: |g|_inf = {:.3e}", gnorm));
  if (o_.max_iterations == 0)
    return finish(SolverStatus::max_iterations, "max_iterations is 0");
  if (o_.past > 0) past_f_(0) = fx;

  double last_step = kNaN;  // |x_{k+1} - x_k|, scales the first step after a reset
  for (;;) {
    // Steepest descent with the given first step (the first iteration, resets and retries).
    auto steepest = [&]() {
      clear_history();
      d_ = -g_;
      const double gn = g_.norm();
      const double alpha = last_step / gn;  // the last step's length, if there was one
      return (alpha > 0.0 && std::isfinite(alpha)) ? alpha : std::min(1.0, 1.0 / gn);
    };
    double alpha0 = 1.0;
    double slope0 = kNaN;
    if (count_ > 0) {
      compute_direction();
      slope0 = g_.dot(d_);
    }
    if (!(slope0 < 0.0)) {  // no history, or rounding broke the descent property
      alpha0 = steepest();
      slope0 = -g_.squaredNorm();
    }

    LinePoint step;
    SearchResult result = line_search(alpha0, fx, slope0, &step);
    if ((result == SearchResult::failed || result == SearchResult::non_finite) && count_ > 0) {
      // The quasi-Newton model may be stale: try once more along -g before giving up.
      alpha0 = steepest();
      slope0 = -g_.squaredNorm();
      result = line_search(alpha0, fx, slope0, &step);
    }
    switch (result) {
      case SearchResult::accepted: break;
      case SearchResult::time_limit:
        return finish(SolverStatus::time_limit,
                      fmt::format("time limit of {} s reached inside a line search after {} "
                                  "iterations",
                                  o_.time_limit, iterations));
      case SearchResult::non_finite:
        return finish(SolverStatus::non_finite,
                      fmt::format("every one of the {} trial points of the line search in "
                                  "iteration {} gave a non-finite cost or gradient",
                                  trials_, iterations + 1));
      case SearchResult::failed:
        return finish(SolverStatus::line_search_failed,
                      fmt::format("no step satisfying the strong Wolfe conditions (c1 = {}, "
                                  "c2 = {}) found within {} trials in iteration {}, also along "
                                  "steepest descent; |g|_inf = {:.3e}",
                                  o_.wolfe_c1, o_.wolfe_c2, trials_, iterations + 1, gnorm));
    }

    update_history();
    x_.swap(x_trial_);  // pointer swaps, no allocation
    g_.swap(g_trial_);
    fx = step.f;
    ++iterations;
    last_step = std::abs(step.alpha) * d_.norm();
    gnorm = inf_norm(g_);

    bool small_decrease = false;
    double decrease = kNaN;
    if (o_.past > 0) {
      const int slot = iterations % o_.past;
      if (iterations >= o_.past) {
        decrease = past_f_(slot) - fx;
        small_decrease = decrease <= o_.function_tolerance * std::max(1.0, std::abs(fx));
      }
      past_f_(slot) = fx;
    }

    bool keep_going = true;
    if (o_.callback) {
      IterationInfo info;
      info.iteration = iterations;
      info.evaluations = evaluations_;
      info.cost = fx;
      info.gradient_norm = gnorm;
      info.step = last_step;
      info.elapsed_s = elapsed_s();
      keep_going = o_.callback(info);
    }

    if (gradient_small(gnorm))
      return finish(SolverStatus::converged,
                    fmt::format("gradient tolerance reached: |g|_inf = {:.3e} <= {:.3e} * "
                                "max(1, |x|_inf)",
                                gnorm, o_.gradient_tolerance));
    if (small_decrease)
      return finish(SolverStatus::converged,
                    fmt::format("function tolerance reached: the cost fell by {:.3e} over the "
                                "last {} iterations, <= {:.3e} * max(1, |f|)",
                                decrease, o_.past, o_.function_tolerance));
    if (!keep_going)
      return finish(SolverStatus::stopped,
                    fmt::format("the iteration callback asked to stop after iteration {}",
                                iterations));
    if (iterations >= o_.max_iterations)
      return finish(SolverStatus::max_iterations,
                    fmt::format("reached max_iterations = {} with |g|_inf = {:.3e}",
                                o_.max_iterations, gnorm));
    if (out_of_time())
      return finish(SolverStatus::time_limit,
                    fmt::format("time limit of {} s reached after {} iterations", o_.time_limit,
                                iterations));
  }
}

}  // namespace

SolverSummary LbfgsSolver::solve(Objective& f, VecX& x, const SolverOptions& options) {
  const auto start = Clock::now();
  auto early = [&](SolverStatus status, std::string message) {
    SolverSummary summary;
    summary.status = status;
    summary.message = std::move(message);
    summary.raw_code = static_cast<int>(status);
    summary.time_ms = 1e3 * std::chrono::duration<double>(Clock::now() - start).count();
    return summary;
  };
  std::string why;
  if (!options.IsValid(&why)) return early(SolverStatus::failed, "invalid options: " + why);
  const int n = f.dimension();
  if (n < 0 || x.size() != n)
    return early(SolverStatus::failed,
                 fmt::format("x has {} entries but the objective has dimension {}", x.size(), n));
  LbfgsRun run(f, options, n);
  return run.run(x);
}

}  // namespace omnitraj
