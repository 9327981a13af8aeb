// The tilt rate of a tilt-rotor's rotors: |d alpha_i / dt| <= max for every rotor i, with
// alpha_i the tilt of the minimum-norm allocation (state/actuators.hpp). With (u_i, v_i) the rows
// 2i, 2i+1 of x = P w, w = [f_b; tau_b] and w' its time derivative (penalties/body_wrench):
//   alpha_i' = (u_i v_i' - v_i u_i') / T_i^2,  T_i^2 = u_i^2 + v_i^2,
// so the term reads the body torque's rate, hence the angular jerk (kNeedAngularJerk: the
// attitude map's third order). Penalty sum_i max(|alpha_i'| - max, 0)^3, C2, zero inside.
// Where a rotor's thrust passes through zero its minimum-norm tilt turns ever faster (as 1/T);
// at T_i <= Allocation::kZeroThrust the rate and its gradient are taken as 0, as Allocation does.
#pragma once

#include <vector>

#include "penalties/body_wrench.hpp"
#include "penalties/penalty.hpp"
#include "state/actuators.hpp"

namespace omnitraj {

class TiltRateLimit final : public Penalty {
 public:
  using Vec6 = Eigen::Matrix<double, 6, 1>;

  // Validates the actuators as Allocation does (std::invalid_argument starting with the field
  // path); needs tilting rotors and max > 0 (rad/s).
  TiltRateLimit(const RigidBody& body, const Actuators& actuators, double max);

  unsigned needs() const override {
    return kNeedAttitude | kNeedAngularVelocity | kNeedAngularAcceleration | kNeedAngularJerk |
           kNeedJerk;
  }
  double evaluate(const SampleState& s, double scale, StateGradient& grad) const override;
  // The largest |alpha_i'| - max over the rotors (rad/s).
  double violation(const SampleState& s) const override;
  std::string unit() const override { return "rad/s"; }
  double limit() const override { return max_; }
  // 2n residuals per sample: alpha_i' - max for i = 0..n-1, then -max - alpha_i'.
  int residual_count(int) const override { return 2 * static_cast<int>(rows_.size()); }
  void residuals(const SampleState& s, double* r, StateGradient* rows) const override;

  int rotors() const { return static_cast<int>(rows_.size()); }
  // Rotor i's tilt rate at s (rad/s).
  double rate(const SampleState& s, int i) const;

 private:
  struct Row {
    Vec6 u, v;  // rows of P
  };
  struct Wrench {
    Vec6 w, dw;  // [f_b; tau_b] and its time derivative
  };
  Wrench wrench(const SampleState& s) const;
  // Rotor r's rate at the wrench and, when the pointers are not null, its gradients in w and w'.
  double rate_of(const Row& r, const Wrench& w, Vec6* d_w, Vec6* d_dw) const;
  // ADDS (dw/dstate)^T g + (dw'/dstate)^T g_rate to grad.
  void add_vjp(const SampleState& s, const Vec6& g, const Vec6& g_rate, StateGradient& grad) const;

  RigidBody body_;
  std::vector<Row> rows_;  // sized at construction; evaluate only reads it
  double max_;
};

}  // namespace omnitraj
