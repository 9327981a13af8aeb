#include "penalties/rotor_limits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace omnitraj {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

RotorLimit::RotorLimit(RotorQuantity which, const RigidBody& body, const Actuators& actuators)
    : which_(which), body_(body), limit_(std::numeric_limits<double>::infinity()) {
  const Allocation allocation(actuators);  // validates; P is copied row by row below
  tilting_ = allocation.tilting();
  if (which == RotorQuantity::tilt && !tilting_)
    throw std::invalid_argument("rotors: fixed-tilt rotors have no tilt angle to limit");
  const Eigen::MatrixXd& P = allocation.pinv();
  const int n = allocation.rotors();
  rotors_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Rotor& rotor = actuators.rotors[i];
    Row& r = rotors_[i];
    r.u = P.row(tilting_ ? 2 * i : i).transpose();
    r.v = tilting_ ? Vec6(P.row(2 * i + 1).transpose()) : Vec6::Zero();
    if (which == RotorQuantity::thrust) {
      r.lower = rotor.f_min, r.upper = rotor.f_max;  // f_min < f_max: Allocation checked
      limit_ = std::min(limit_, r.upper - r.lower);
    } else {
      r.lower = rotor.tilt_min, r.upper = rotor.tilt_max;
      if (!(r.lower < r.upper))
        throw std::invalid_argument("rotors[" + std::to_string(i) +
                                    "].tilt_max: not above tilt_min (an empty tilt range)");
      limit_ = std::min(limit_, 0.5 * (r.upper - r.lower));
    }
    r.centre = 0.5 * (r.lower + r.upper);
  }
}

RotorLimit::Vec6 RotorLimit::wrench(const SampleState& s) const {
  Vec6 w;
  w << body_force(body_, s), body_torque(body_, s);
  return w;
}

void RotorLimit::add_vjp(const SampleState& s, const Vec6& g, StateGradient& grad) const {
  add_body_force_vjp(body_, s, g.head<3>(), grad);
  add_body_torque_vjp(body_, s, g.tail<3>(), grad);
}

// Fixed-tilt: T = u . w, dT/dw = u. Tilt-rotor, with u = r.u . w, v = r.v . w, T = |(u, v)|:
// dT/dw = (u r.u + v r.v) / T, d atan2(v, u)/dw = (u r.v - v r.u) / T^2.
double RotorLimit::quantity(const Row& r, const Vec6& w, Vec6* dq) const {
  const double u = r.u.dot(w);
  if (!tilting_) {
    if (dq) *dq = r.u;
    return u;
  }
  const double v = r.v.dot(w), T = std::hypot(u, v);  // hypot, as Allocation::allocate
  const bool zero = T <= Allocation::kZeroThrust;
  if (which_ == RotorQuantity::thrust) {
    if (dq) *dq = zero ? Vec6::Zero() : Vec6((u * r.u + v * r.v) / T);
    return T;
  }
  // The tilt on (centre - pi, centre + pi]: atan2 is in [-pi, pi] and so is the centre.
  double d = std::atan2(v, u) - r.centre;
  if (d > kPi)
    d -= 2.0 * kPi;
  else if (d <= -kPi)
    d += 2.0 * kPi;
  if (dq) *dq = zero ? Vec6::Zero() : Vec6((u * r.v - v * r.u) / (T * T));
  return r.centre + d;
}

double RotorLimit::value(const SampleState& s, int i) const {
  return quantity(rotors_.at(i), wrench(s), nullptr);
}

double RotorLimit::evaluate(const SampleState& s, double scale, StateGradient& grad) const {
  const Vec6 w = wrench(s);
  double f = 0.0;
  Vec6 g = Vec6::Zero(), dq;  // g = df/dw
  for (const Row& r : rotors_) {
    const double q = quantity(r, w, &dq);
    const double over = q - r.upper, under = r.lower - q;
    if (over > 0.0) {
      f += over * over * over;
      g += 3.0 * over * over * dq;
    } else if (under > 0.0) {
      f += under * under * under;
      g -= 3.0 * under * under * dq;
    }
  }
  if (f > 0.0) add_vjp(s, scale * g, grad);
  return f;
}

double RotorLimit::violation(const SampleState& s) const {
  const Vec6 w = wrench(s);
  double worst = -std::numeric_limits<double>::infinity();
  for (const Row& r : rotors_) {
    const double q = quantity(r, w, nullptr);
    if (std::isnan(q)) return q;  // never "inside" (std::max would drop it)
    worst = std::max({worst, q - r.upper, r.lower - q});
  }
  return worst;
}

void RotorLimit::residuals(const SampleState& s, double* r, StateGradient* rows) const {
  const Vec6 w = wrench(s);
  const int n = rotors();
  Vec6 dq;
  for (int i = 0; i < n; ++i) {
    const Row& row = rotors_[i];
    const double q = quantity(row, w, rows ? &dq : nullptr);
    r[i] = q - row.upper;
    r[n + i] = row.lower - q;
    if (rows) {
      add_vjp(s, dq, rows[i]);
      add_vjp(s, -dq, rows[n + i]);
    }
  }
}

}  // namespace omnitraj
