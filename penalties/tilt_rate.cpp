#include "penalties/tilt_rate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace omnitraj {

TiltRateLimit::TiltRateLimit(const RigidBody& body, const Actuators& actuators, double max)
    : body_(body), max_(max) {
  const Allocation allocation(actuators);  // validates
  if (!allocation.tilting())
    throw std::invalid_argument("rotors: fixed-tilt rotors have no tilt rate to limit");
  if (!(max > 0.0) || !std::isfinite(max))
    throw std::invalid_argument("tilt_rate_limit: must be a positive number of rad/s");
  const Eigen::MatrixXd& P = allocation.pinv();
  rows_.resize(static_cast<std::size_t>(allocation.rotors()));
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    rows_[i].u = P.row(2 * static_cast<Eigen::Index>(i)).transpose();
    rows_[i].v = P.row(2 * static_cast<Eigen::Index>(i) + 1).transpose();
  }
}

TiltRateLimit::Wrench TiltRateLimit::wrench(const SampleState& s) const {
  Wrench w;
  w.w << body_force(body_, s), body_torque(body_, s);
  w.dw << body_force_rate(body_, s), body_torque_rate(body_, s);
  return w;
}

void TiltRateLimit::add_vjp(const SampleState& s, const Vec6& g, const Vec6& g_rate,
                            StateGradient& grad) const {
  add_body_force_vjp(body_, s, g.head<3>(), grad);
  add_body_torque_vjp(body_, s, g.tail<3>(), grad);
  add_body_force_rate_vjp(body_, s, g_rate.head<3>(), grad);
  add_body_torque_rate_vjp(body_, s, g_rate.tail<3>(), grad);
}

// rate = (u v' - v u') / T^2: d/du = (v' - 2 u rate) / T^2, d/dv = (-u' - 2 v rate) / T^2,
// d/du' = -v / T^2, d/dv' = u / T^2, and u = r.u . w etc.
double TiltRateLimit::rate_of(const Row& r, const Wrench& w, Vec6* d_w, Vec6* d_dw) const {
  const double u = r.u.dot(w.w), v = r.v.dot(w.w);
  const double T2 = u * u + v * v;
  // (A NaN wrench falls through, so that the rate and the violation are NaN, never "inside".)
  if (T2 <= Allocation::kZeroThrust * Allocation::kZeroThrust) {
    if (d_w) d_w->setZero(), d_dw->setZero();
    return 0.0;
  }
  const double du = r.u.dot(w.dw), dv = r.v.dot(w.dw);
  const double rate = (u * dv - v * du) / T2;
  if (d_w) {
    *d_w = ((dv - 2.0 * u * rate) * r.u - (du + 2.0 * v * rate) * r.v) / T2;
    *d_dw = (u * r.v - v * r.u) / T2;
  }
  return rate;
}

double TiltRateLimit::rate(const SampleState& s, int i) const {
  return rate_of(rows_.at(static_cast<std::size_t>(i)), wrench(s), nullptr, nullptr);
}

double TiltRateLimit::evaluate(const SampleState& s, double scale, StateGradient& grad) const {
  const Wrench w = wrench(s);
  double f = 0.0;
  Vec6 g = Vec6::Zero(), g_rate = Vec6::Zero(), d_w, d_dw;
  for (const Row& r : rows_) {
    const double rate = rate_of(r, w, &d_w, &d_dw);
    const double over = std::abs(rate) - max_;
    if (!(over > 0.0)) continue;
    f += over * over * over;
    const double slope = (rate > 0.0 ? 3.0 : -3.0) * over * over;
    g += slope * d_w;
    g_rate += slope * d_dw;
  }
  if (f > 0.0) add_vjp(s, scale * g, scale * g_rate, grad);
  return f;
}

double TiltRateLimit::violation(const SampleState& s) const {
  const Wrench w = wrench(s);
  double worst = -std::numeric_limits<double>::infinity();
  for (const Row& r : rows_) {
    const double excess = std::abs(rate_of(r, w, nullptr, nullptr)) - max_;
    if (std::isnan(excess)) return excess;  // std::max would drop it
    worst = std::max(worst, excess);
  }
  return worst;
}

void TiltRateLimit::residuals(const SampleState& s, double* r, StateGradient* rows) const {
  const Wrench w = wrench(s);
  const int n = rotors();
  Vec6 d_w, d_dw;
  for (int i = 0; i < n; ++i) {
    const double rate = rate_of(rows_[static_cast<std::size_t>(i)], w, rows ? &d_w : nullptr,
                                rows ? &d_dw : nullptr);
    r[i] = rate - max_;
    r[n + i] = -max_ - rate;
    if (rows) {
      add_vjp(s, d_w, d_dw, rows[i]);
      add_vjp(s, -d_w, -d_dw, rows[n + i]);
    }
  }
}

}  // namespace omnitraj
