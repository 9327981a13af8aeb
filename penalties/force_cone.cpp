#include "penalties/force_cone.hpp"

#include <cmath>

namespace omnitraj {

ForceCone::ForceCone(const RigidBody& body, double half_angle, const Vec3& axis)
    : body_(body),
      half_angle_(half_angle),
      cos_(std::cos(half_angle)),
      inv_sin_(1.0 / std::sin(half_angle)),
      axis_(axis.normalized()) {}

double ForceCone::evaluate(const SampleState& s, double scale, StateGradient& grad) const {
  const Vec3 f = body_force(body_, s);
  const double n = f.norm();
  const double g = (cos_ * n - axis_.dot(f)) * inv_sin_;
  if (!(g > 0.0) || n == 0.0) return 0.0;
  // dg/df = (cos(alpha) f / |f| - e) / sin(alpha).
  const Vec3 dg = (cos_ / n * f - axis_) * inv_sin_;
  add_body_force_vjp(body_, s, (scale * 3.0 * g * g) * dg, grad);
  return g * g * g;
}

double ForceCone::violation(const SampleState& s) const {
  const Vec3 f = body_force(body_, s);
  if (f.squaredNorm() == 0.0) return -half_angle_;
  return std::atan2(axis_.cross(f).norm(), axis_.dot(f)) - half_angle_;
}

void ForceCone::residuals(const SampleState& s, double* r, StateGradient* rows) const {
  const Vec3 f = body_force(body_, s);
  const double n = f.norm();
  r[0] = (cos_ * n - axis_.dot(f)) * inv_sin_;
  if (rows) {
    const Vec3 dg = ((n > 0.0 ? cos_ / n : 0.0) * f - axis_) * inv_sin_;
    add_body_force_vjp(body_, s, dg, rows[0]);
  }
}

}  // namespace omnitraj
