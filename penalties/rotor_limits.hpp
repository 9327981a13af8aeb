// The rotors' own limits, through the minimum-norm allocation of the body wrench
// w = [f_b; tau_b] (penalties/body_wrench, state/actuators.hpp: x = P w, P the pseudo-inverse):
//  - thrust: f_min_i <= T_i <= f_max_i for every rotor i, with T_i = x_i (fixed-tilt, linear in
//    w) or T_i = |(u_i, v_i)| (tilt-rotor, (u_i, v_i) = rows 2i, 2i+1 of x);
//  - tilt (tilt-rotors only): tilt_min_i <= alpha_i <= tilt_max_i, alpha_i = atan2(v_i, u_i)
//    taken on the turn centred on the range, (c_i - pi, c_i + pi] with c_i its midpoint, so that
//    the excess is the angle to the nearer end (the value is continuous where the angle wraps,
//    at c_i + pi, its gradient flips sign there).
// Penalty sum_i max(q_i - upper_i, 0)^3 + max(lower_i - q_i, 0)^3: C2 in q, zero inside.
// At T_i <= Allocation::kZeroThrust the gradients of T_i and alpha_i are taken as 0 (as the
// Allocation does: the tilt is then set by rounding); near it the tilt's gradient grows as 1/T_i.
#pragma once

#include <vector>

#include "penalties/body_wrench.hpp"
#include "penalties/penalty.hpp"
#include "state/actuators.hpp"

namespace omnitraj {

enum class RotorQuantity { thrust, tilt };

class RotorLimit final : public Penalty {
 public:
  using Vec6 = Eigen::Matrix<double, 6, 1>;

  // Bounds from the rotors: [f_min_i, f_max_i] or [tilt_min_i, tilt_max_i]. Validates the
  // actuators as Allocation does (std::invalid_argument starting with the field path, e.g.
  // "rotors[2].f_max: "); tilt also needs tilting rotors and tilt_min_i < tilt_max_i.
  RotorLimit(RotorQuantity which, const RigidBody& body, const Actuators& actuators);

  // The wrench needs the attitude, and the torque omega and omega_dot.
  unsigned needs() const override {
    return kNeedAttitude | kNeedAngularVelocity | kNeedAngularAcceleration;
  }
  double evaluate(const SampleState& s, double scale, StateGradient& grad) const override;
  // The largest excess over a bound, over the rotors (N or rad).
  double violation(const SampleState& s) const override;
  std::string unit() const override { return which_ == RotorQuantity::thrust ? "N" : "rad"; }
  // Tolerances are a fraction of the narrowest thrust range f_max - f_min (= f_max for the
  // usual f_min = 0, the number a report calls the limit), or of half the narrowest tilt
  // range (= max for a range centred on 0).
  double limit() const override { return limit_; }
  // 2n residuals per sample: q_i - upper_i for i = 0..n-1, then lower_i - q_i.
  int residual_count(int) const override { return 2 * static_cast<int>(rotors_.size()); }
  void residuals(const SampleState& s, double* r, StateGradient* rows) const override;

  int rotors() const { return static_cast<int>(rotors_.size()); }
  // Rotor i's thrust (N) or tilt (rad, on the turn centred on its range) at s.
  double value(const SampleState& s, int i) const;

 private:
  struct Row {
    Vec6 u, v;  // rows of P: u_i (or T_i, fixed-tilt) and v_i (tilt-rotor) = row . w
    double lower, upper, centre;
  };
  Vec6 wrench(const SampleState& s) const;
  // Rotor r's quantity at the wrench w and, when dq is not null, its gradient in w.
  double quantity(const Row& r, const Vec6& w, Vec6* dq) const;
  // ADDS (dw/dstate)^T g to grad.
  void add_vjp(const SampleState& s, const Vec6& g, StateGradient& grad) const;

  RotorQuantity which_;
  RigidBody body_;
  bool tilting_;
  std::vector<Row> rotors_;  // sized at construction; evaluate only reads it
  double limit_;
};

}  // namespace omnitraj
