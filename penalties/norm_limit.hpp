// |x| <= max for one vector of the state (velocity, acceleration, angular velocity, ...), with
// the paper's penalty f = max(g, 0)^3, g = |x|^2 - max^2: smooth (C2) and zero where the limit
// holds. `normalised` uses g = (|x|^2 - max^2) / max^2 instead, so that a weight pulls alike at
// any limit: with the paper's g the pull for a given relative overshoot falls as max^6, and a
// limit well below 1 (in its unit) is held only loosely at the usual weights.
#pragma once

#include "penalties/penalty.hpp"

namespace omnitraj {

enum class StateVector { velocity, acceleration, jerk, angular_velocity, angular_acceleration };

class NormLimit final : public Penalty {
 public:
  NormLimit(StateVector which, double max, bool normalised = false);

  unsigned needs() const override;
  double evaluate(const SampleState& s, double scale, StateGradient& grad) const override;
  // For the angular velocity: when the bound on |omega| is within the limit (with a margin
  // for rounding, since the bound and |omega| are computed differently).
  bool inactive_for_any_attitude(const SampleState& s,
                                 const AttitudeBounds& bounds) const override;
  double violation(const SampleState& s) const override;
  // |x| - max with the interval's bound on |x| (none for the angular acceleration).
  double violation_bound(const StateBounds& bounds) const override;
  std::string unit() const override;
  double limit() const override { return max_; }
  // One residual per sample, r = (|x|^2 - max^2) / (2 max): smooth even at x = 0 (unlike
  // |x| - max) and equal to |x| - max to first order at the limit, so it is in the limit's unit.
  int residual_count(int) const override { return 1; }
  void residuals(const SampleState& s, double* r, StateGradient* rows) const override;

 private:
  // The field `which_` names, as members chosen once: evaluate() runs at every sample.
  const Vec3& pick(const SampleState& s) const { return s.*state_field_; }
  Vec3& pick(StateGradient& g) const { return g.*gradient_field_; }

  StateVector which_;
  Vec3 SampleState::*state_field_;
  Vec3 StateGradient::*gradient_field_;
  double max_, max_sq_;
  double g_scale_;  // 1, or 1 / max^2 when normalised
};

}  // namespace omnitraj
