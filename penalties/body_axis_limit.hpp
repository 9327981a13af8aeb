// lower_i <= x_i <= upper_i for each body axis i of the body force (N) or the body torque
// (N m): the actuator box of a multirotor whose thrust and torque authority differ per axis.
// Penalty sum_i max(x_i - upper_i, 0)^3 + max(lower_i - x_i, 0)^3: C2, zero inside the box.
#pragma once

#include "penalties/body_wrench.hpp"
#include "penalties/penalty.hpp"

namespace omnitraj {

enum class BodyVector { force, torque };

class BodyAxisLimit final : public Penalty {
 public:
  // Requires lower < upper on every axis.
  BodyAxisLimit(BodyVector which, const RigidBody& body, const Vec3& lower, const Vec3& upper);

  unsigned needs() const override;
  double evaluate(const SampleState& s, double scale, StateGradient& grad) const override;
  // The largest excess over a bound, over the three axes (N or N m).
  double violation(const SampleState& s) const override;
  std::string unit() const override { return which_ == BodyVector::force ? "N" : "N m"; }
  // Tolerances are a fraction of the tightest axis' half range.
  double limit() const override { return half_range_; }
  // Six residuals per sample: x_i - upper_i, then lower_i - x_i, for i = x, y, z.
  int residual_count(int) const override { return 6; }
  void residuals(const SampleState& s, double* r, StateGradient* rows) const override;

 private:
  Vec3 value(const SampleState& s) const;
  void add_vjp(const SampleState& s, const Vec3& w, StateGradient& grad) const;

  BodyVector which_;
  RigidBody body_;
  Vec3 lower_, upper_;
  double half_range_;
};

}  // namespace omnitraj
