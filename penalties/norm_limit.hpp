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

 private:
  const Vec3& pick(const SampleState& s) const;
  Vec3& pick(StateGradient& g) const;

  StateVector which_;
  double max_, max_sq_;
};

}  // namespace omnitraj
