#include "penalties/body_axis_limit.hpp"

#include <algorithm>

namespace omnitraj {

BodyAxisLimit::BodyAxisLimit(BodyVector which, const RigidBody& body, const Vec3& lower,
                             const Vec3& upper)
    : which_(which),
      body_(body),
      lower_(lower),
      upper_(upper),
      half_range_(0.5 * (upper - lower).minCoeff()) {}

unsigned BodyAxisLimit::needs() const {
  return which_ == BodyVector::force
             ? kNeedAttitude
             : kNeedAttitude | kNeedAngularVelocity | kNeedAngularAcceleration;
}

Vec3 BodyAxisLimit::value(const SampleState& s) const {
  return which_ == BodyVector::force ? body_force(body_, s) : body_torque(body_, s);
}

void BodyAxisLimit::add_vjp(const SampleState& s, const Vec3& w, StateGradient& grad) const {
  if (which_ == BodyVector::force)
    add_body_force_vjp(body_, s, w, grad);
  else
    add_body_torque_vjp(body_, s, w, grad);
}

double BodyAxisLimit::evaluate(const SampleState& s, double scale, StateGradient& grad) const {
  const Vec3 x = value(s);
  double f = 0.0;
  Vec3 w = Vec3::Zero();  // df/dx
  for (int i = 0; i < 3; ++i) {
    const double over = x[i] - upper_[i], under = lower_[i] - x[i];
    if (over > 0.0) {
      f += over * over * over;
      w[i] = 3.0 * over * over;
    } else if (under > 0.0) {
      f += under * under * under;
      w[i] = -3.0 * under * under;
    }
  }
  if (f > 0.0) add_vjp(s, scale * w, grad);
  return f;
}

double BodyAxisLimit::violation(const SampleState& s) const {
  const Vec3 x = value(s);
  return std::max((x - upper_).maxCoeff(), (lower_ - x).maxCoeff());
}

void BodyAxisLimit::residuals(const SampleState& s, double* r, StateGradient* rows) const {
  const Vec3 x = value(s);
  for (int i = 0; i < 3; ++i) {
    r[i] = x[i] - upper_[i];
    r[3 + i] = lower_[i] - x[i];
    if (rows) {
      add_vjp(s, Vec3::Unit(i), rows[i]);
      add_vjp(s, -Vec3::Unit(i), rows[3 + i]);
    }
  }
}

}  // namespace omnitraj
