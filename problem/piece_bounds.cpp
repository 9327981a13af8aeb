#include "problem/piece_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omnitraj {
namespace {

// Each bound is widened by this fraction: the Taylor shift and the sums round, and a bound
// that is tight (every term of one sign at an end) could otherwise fall an ulp below.
constexpr double kRounding = 1e-9;

// j! / (j - k)!
double falling(int j, int k) {
  double f = 1.0;
  for (int i = 0; i < k; ++i) f *= j - i;
  return f;
}

}  // namespace

PieceBounds::PieceBounds(const double* c, int order, double a, double b)
    : n_(2 * order), h_(0.5 * std::abs(b - a)) {
  if (n_ < 1 || n_ > kMaxCoefficients)
    throw std::invalid_argument("PieceBounds: order out of range");
  const double m = 0.5 * (a + b);
  // Repeated synthetic division by (t - m) (a Taylor shift): after pass i, row i holds the
  // coefficient of (t - m)^i. Starting from the coefficients, every pass is Horner's rule.
  for (int j = 0; j < n_; ++j)
    for (int col = 0; col < 6; ++col) d_[j][col] = c[j * 6 + col];
  for (int i = 0; i < n_; ++i)
    for (int j = n_ - 2; j >= i; --j)
      for (int col = 0; col < 6; ++col) d_[j][col] += m * d_[j + 1][col];
}

double PieceBounds::position(int k) const {
  double sum = 0.0, hp = 1.0;
  for (int j = k; j < n_; ++j, hp *= h_)
    sum += falling(j, k) * std::sqrt(d_[j][0] * d_[j][0] + d_[j][1] * d_[j][1] +
                                     d_[j][2] * d_[j][2]) * hp;
  return sum * (1.0 + kRounding);
}

double PieceBounds::column(int col, int k) const {
  double sum = 0.0, hp = 1.0;
  for (int j = k; j < n_; ++j, hp *= h_) sum += falling(j, k) * std::abs(d_[j][col]) * hp;
  return sum * (1.0 + kRounding);
}

Vec3 PieceBounds::sigma_rate() const { return Vec3(column(3, 1), column(4, 1), column(5, 1)); }

double PieceBounds::sigma_radius() const {
  double sum = 0.0, hp = h_;
  for (int j = 1; j < n_; ++j, hp *= h_)
    sum += std::sqrt(d_[j][3] * d_[j][3] + d_[j][4] * d_[j][4] + d_[j][5] * d_[j][5]) * hp;
  return sum * (1.0 + kRounding) + kRounding * sigma_centre().norm();
}

double PieceBounds::sigma_rate_radius() const {
  double sum = 0.0, hp = h_;
  for (int j = 2; j < n_; ++j, hp *= h_)
    sum += j * std::sqrt(d_[j][3] * d_[j][3] + d_[j][4] * d_[j][4] + d_[j][5] * d_[j][5]) * hp;
  return sum * (1.0 + kRounding) + kRounding * sigma_rate_centre().norm();
}

double PieceBounds::angular_speed(const AttitudeMap& map) const {
  const double box = map.angular_speed_bound_over(sigma_centre(), sigma_radius(), sigma_rate());
  const double G = map.jacobian_norm_bound(), L = map.jacobian_lipschitz();
  if (!std::isfinite(G) || !std::isfinite(L)) return box;
  AttitudeState at;
  SigmaJet jet;
  jet.s = sigma_centre();
  jet.ds = sigma_rate_centre();
  map.forward(jet, AttitudeOrder::second, at, nullptr);
  const double dr = sigma_rate_radius();
  const double centre = at.omega.norm() * (1.0 + kRounding) + G * dr +
                        L * sigma_radius() * (jet.ds.norm() + dr);
  return std::min(box, centre);
}

}  // namespace omnitraj
