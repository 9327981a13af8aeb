// The angle between the body's z axis (R e_z) and the world vertical at most max: a tilt limit,
// for payloads or sensors that must stay roughly level. cos(tilt) = R_zz, so with
//   g = (cos(max) - R_zz) / sin(max)
// (about the excess angle in rad near the limit) the penalty is max(g, 0)^3.
#pragma once

#include "penalties/penalty.hpp"

namespace omnitraj {

class TiltLimit final : public Penalty {
 public:
  explicit TiltLimit(double max);  // max in (0, pi)

  unsigned needs() const override { return kNeedAttitude; }
  double evaluate(const SampleState& s, double scale, StateGradient& grad) const override;
  double violation(const SampleState& s) const override;  // tilt - max (rad)
  std::string unit() const override { return "rad"; }
  double limit() const override { return max_; }
  int residual_count(int) const override { return 1; }  // g above
  void residuals(const SampleState& s, double* r, StateGradient* rows) const override;

 private:
  double max_, cos_, inv_sin_;
};

}  // namespace omnitraj
