#include "penalties/norm_limit.hpp"

namespace omnitraj {

namespace {

// SampleState and StateGradient name these fields alike.
template <class State>
Vec3 State::*field_of(StateVector which) {
  switch (which) {
    case StateVector::velocity: return &State::v;
    case StateVector::acceleration: return &State::a;
    case StateVector::jerk: return &State::j;
    case StateVector::angular_velocity: return &State::omega;
    default: return &State::omega_dot;
  }
}

}  // namespace

NormLimit::NormLimit(StateVector which, double max, bool normalised)
    : which_(which),
      state_field_(field_of<SampleState>(which)),
      gradient_field_(field_of<StateGradient>(which)),
      max_(max),
      max_sq_(max * max),
      g_scale_(normalised ? 1.0 / max_sq_ : 1.0) {}

unsigned NormLimit::needs() const {
  switch (which_) {
    case StateVector::jerk: return kNeedJerk;
    case StateVector::angular_velocity: return kNeedAttitude | kNeedAngularVelocity;
    case StateVector::angular_acceleration:
      return kNeedAttitude | kNeedAngularVelocity | kNeedAngularAcceleration;
    default: return 0;
  }
}

double NormLimit::evaluate(const SampleState& s, double scale, StateGradient& grad) const {
  const Vec3& x = pick(s);
  const double g = g_scale_ * (x.squaredNorm() - max_sq_);
  if (g <= 0.0) return 0.0;
  // f = g^3, df/dx = 3 g^2 * 2 g_scale x.
  pick(grad) += (scale * 6.0 * g * g * g_scale_) * x;
  return g * g * g;
}

bool NormLimit::inactive_for_any_attitude(const SampleState& /*s*/,
                                          const AttitudeBounds& bounds) const {
  if (which_ != StateVector::angular_velocity) return false;
  const double b = bounds.angular_speed() * (1.0 + 1e-9);
  return b * b <= max_sq_;
}

void NormLimit::residuals(const SampleState& s, double* r, StateGradient* rows) const {
  const Vec3& x = pick(s);
  r[0] = (x.squaredNorm() - max_sq_) / (2.0 * max_);
  if (rows) pick(rows[0]) += x / max_;
}

double NormLimit::violation(const SampleState& s) const { return pick(s).norm() - max_; }

double NormLimit::violation_bound(const StateBounds& b) const {
  switch (which_) {
    case StateVector::velocity: return b.speed - max_;
    case StateVector::acceleration: return b.acceleration - max_;
    case StateVector::jerk: return b.jerk - max_;
    case StateVector::angular_velocity: return b.angular_speed - max_;
    case StateVector::angular_acceleration: break;
  }
  return StateBounds::kUnknown;
}

std::string NormLimit::unit() const {
  switch (which_) {
    case StateVector::velocity: return "m/s";
    case StateVector::acceleration: return "m/s^2";
    case StateVector::jerk: return "m/s^3";
    case StateVector::angular_velocity: return "rad/s";
    default: return "rad/s^2";
  }
}

}  // namespace omnitraj
