// Bounds on one polynomial piece's derivatives over an interval of its local time, from its
// coefficients alone: the certificate between samples (problem/certificate.hpp) needs them
// to hold at every instant, not only at samples.
//
// Re-expanded about the interval's centre m, z(m + tau) = sum_j d_j tau^j exactly (a
// polynomial is its own Taylor series), so for |tau| <= h (the half width) the triangle
// inequality gives
//   |z^(k)(m + tau)| <= sum_{j >= k} j! / (j - k)! |d_j| h^(j - k),
// with |.| the Euclidean norm over the position's three columns, or the absolute value of one
// column. Each bound tends to |z^(k)(m)| as h -> 0, so halving an interval tightens it.
#pragma once

#include "attitude/attitude_map.hpp"
#include "core/types.hpp"

namespace omnitraj {

class PieceBounds {
 public:
  // c: the piece's 2s rows of 6 coefficients (ascending powers of local time, row-major, as
  // Minco stores them); the interval [a, b] of local time.
  PieceBounds(const double* c, int order, double a, double b);

  // Bound of |p^(k)| over the interval (k >= 1: velocity, acceleration, jerk, ...).
  double position(int k) const;
  // Per component, a bound of |sigma_i'| over the interval.
  Vec3 sigma_rate() const;
  // sigma at the centre, and a bound of |sigma - sigma(m)| over the interval.
  Vec3 sigma_centre() const { return Vec3(d_[0][3], d_[0][4], d_[0][5]); }
  double sigma_radius() const;
  // sigma' at the centre, and a bound of |sigma' - sigma'(m)| over the interval.
  Vec3 sigma_rate_centre() const { return Vec3(d_[1][3], d_[1][4], d_[1][5]); }
  double sigma_rate_radius() const;
  // A bound of |omega| over the interval: the smaller of the map's bound from the box of
  // sigma' (AttitudeMap::angular_speed_bound_over) and, where the map bounds its Jacobian,
  // |omega| at the centre + G |sigma' - ds_c| + L |sigma - s_c| |sigma'|.
  double angular_speed(const AttitudeMap& map) const;

 private:
  static constexpr int kMaxCoefficients = 16;
  double column(int col, int k) const;  // the bound above for one column
  int n_ = 0;
  double h_ = 0.0;
  double d_[kMaxCoefficients][6] = {};  // d_[j][col]
};

}  // namespace omnitraj
