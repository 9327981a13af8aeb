// The smooth maps that remove the simple constraints from the decision vector:
//  - durations T = T(tau) > 0 for any real tau (C2, rational for tau <= 0, quadratic above);
//  - a position waypoint q = sum_i u_i^2 v_i, u = xi / |xi|, which covers exactly the convex
//    hull of the vertices v_i (a polytope, or the intersection of two consecutive ones).
//    The objective is invariant to |xi|, so a small penalty keeps |xi| near 1 (conditioning).
//  - or a free waypoint, q = xi (three entries), for a joint that the corridor term holds
//    instead: a joint inside one polytope is a sample of both its pieces, so the body there is
//    kept inside like at every other sample, without a hull's redundant coordinates.
#pragma once

#include <vector>

#include "core/types.hpp"

namespace omnitraj {

namespace time_map {
double forward(double tau);          // T(tau) > 0
double derivative(double tau);       // dT/dtau > 0
double inverse(double T);            // tau with T(tau) = T, for T > 0
}  // namespace time_map

class HullMap {
 public:
  HullMap() = default;
  explicit HullMap(std::vector<Vec3> vertices);
  // The free waypoint: q = xi, no vertices, no norm penalty.
  static HullMap free_point();

  bool is_free() const { return free_; }
  int dimension() const { return free_ ? 3 : static_cast<int>(vertices_.size()); }  // of xi
  const std::vector<Vec3>& vertices() const { return vertices_; }  // empty when free

  // q(xi); xi has dimension() entries and must not be zero.
  Vec3 forward(const double* xi) const;
  // ADDS (dq/dxi)^T gq to gxi.
  void backward(const double* xi, const Vec3& gq, double* gxi) const;
  // A xi with |xi| = 1 whose image is `point` (to ~1e-9 of the hull's size) when point is in
  // the hull, else the image is the nearest point of the hull. Free: xi = point.
  VecX inverse(const Vec3& point) const;

  // This waypoint's share of the regulariser: norm_penalty on a hull's xi, 0 when free.
  double regulariser(const double* xi, double weight, double* gxi) const;
  // weight * (|xi|^2 - 1)^2, ADDING its gradient to gxi; returns the value.
  static double norm_penalty(const double* xi, int n, double weight, double* gxi);

 private:
  std::vector<Vec3> vertices_;
  bool free_ = false;
};

}  // namespace omnitraj
