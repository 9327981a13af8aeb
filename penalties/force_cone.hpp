// The body force inside a cone of half angle alpha around a body axis (default z): the thrust
// set of a multirotor with fixed tilted rotors, whose lateral force is a fraction of its
// vertical force. With f the body force and e the unit axis, the force is inside when
//   g = (cos(alpha) |f| - e . f) / sin(alpha) <= 0,
// (g is about |f| times the angle by which f is outside the cone, in N). Penalty max(g, 0)^3.
#pragma once

#include "penalties/body_wrench.hpp"
#include "penalties/penalty.hpp"

namespace omnitraj {

class ForceCone final : public Penalty {
 public:
  // half_angle in (0, pi), axis a unit vector in the body frame.
  ForceCone(const RigidBody& body, double half_angle, const Vec3& axis);

  unsigned needs() const override { return kNeedAttitude; }
  double evaluate(const SampleState& s, double scale, StateGradient& grad) const override;
  // The angle between the force and the axis minus the half angle (rad); a zero force (free
  // fall) has no direction and counts as inside.
  double violation(const SampleState& s) const override;
  std::string unit() const override { return "rad"; }
  double limit() const override { return half_angle_; }
  // One residual, g above (N). Its gradient at f = 0, where |f| has none, uses the axis only.
  int residual_count(int) const override { return 1; }
  void residuals(const SampleState& s, double* r, StateGradient* rows) const override;

 private:
  RigidBody body_;
  double half_angle_, cos_, inv_sin_;
  Vec3 axis_;
};

}  // namespace omnitraj
