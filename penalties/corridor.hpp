// Whole-body safety: every vertex p + R v_l of the vehicle's convex shape inside the piece's
// polytope (shrunk by the safety margin), penalised as sum_{k,l} max(n_k . v_l - d_k, 0)^3.
#pragma once

#include <vector>

#include "penalties/penalty.hpp"

namespace omnitraj {

class CorridorPenalty final : public Penalty {
 public:
  explicit CorridorPenalty(const PenaltyContext& ctx);

  unsigned needs() const override { return kNeedAttitude; }
  double evaluate(const SampleState& s, double scale, StateGradient& grad) const override;
  // When p is farther than the body's circumradius inside every plane.
  bool inactive_for_any_attitude(const SampleState& s,
                                 const AttitudeBounds& bounds) const override;
  // Metres by which the worst vertex is outside the piece's polytope AS GIVEN (not shrunk).
  double violation(const SampleState& s) const override;
  bool measures_body_in_corridor() const override { return true; }
  std::string unit() const override { return "m"; }
  // One residual per (plane k of the shrunk polytope, vertex l), plane-major:
  // r = n_k . (p + R v_l) - d_k, in metres.
  int residual_count(int polytope) const override;
  void residuals(const SampleState& s, double* r, StateGradient* rows) const override;

 private:
  void vertices(std::size_t k, double base, const Vec3& m, double scale, StateGradient& grad,
                double& f) const;

  std::vector<Vec3> shape_;
  // Every shrunk polytope's planes by column, polytope after polytope from
  // plane_begin_[polytope], each padded to an even count with a plane no point reaches
  // (n = 0, d = +inf): the reach test takes two planes per vector operation.
  std::vector<double> nx_, ny_, nz_, d_;
  std::vector<std::size_t> plane_begin_;
  double radius_ = 0.0;  // max |v_l|: a plane farther than this from p cannot be touched
  Vec3 box_centre_, box_half_;  // the vertices' axis-aligned bounding box, body frame
  const std::vector<ConvexPolytope>& given_;
  const std::vector<ConvexPolytope>& shrunk_;
};

}  // namespace omnitraj
