// |x| <= max for one vector of the state (velocity, acceleration, angular velocity, ...), with
// the paper's penalty f = max(|x|^2 - max^2, 0)^3: smooth (C2) and zero where the limit holds.
#pragma once

#include "penalties/penalty.hpp"

namespace omnitraj {

enum class StateVector { velocity, acceleration, jerk, angular_velocity, angular_acceleration };

class NormLimit final : public Penalty {
 public:
  NormLimit(StateVector which, double max);

  unsigned needs() const override;
  double evaluate(const SampleState& s, double scale, StateGradient& grad) const override;
  double violation(const SampleState& s) const override;
  std::string unit() const override;
  double limit() const override { return max_; }
  // One residual per sample, r = (|x|^2 - max^2) / (2 max): smooth even at x = 0 (unlike
  // |x| - max) and equal to |x| - max to first order at the limit, so it is in the limit's unit.
  int residual_count(int) const override { return 1; }
  void residuals(const SampleState& s, double* r, StateGradient* rows) const override;

 private:
  const Vec3& pick(const SampleState& s) const;
  Vec3& pick(StateGradient& g) const;

  StateVector which_;
  double max_, max_sq_;
};

}  // namespace omnitraj
