#include "penalties/tilt_limit.hpp"

#include <algorithm>
#include <cmath>

namespace omnitraj {

TiltLimit::TiltLimit(double max)
    : max_(max), cos_(std::cos(max)), inv_sin_(1.0 / std::sin(max)) {}

double TiltLimit::evaluate(const SampleState& s, double scale, StateGradient& grad) const {
  const double g = (cos_ - s.R(2, 2)) * inv_sin_;
  if (g <= 0.0) return 0.0;
  grad.R(2, 2) -= scale * 3.0 * g * g * inv_sin_;
  return g * g * g;
}

double TiltLimit::violation(const SampleState& s) const {
  return std::acos(std::clamp(s.R(2, 2), -1.0, 1.0)) - max_;
}

void TiltLimit::residuals(const SampleState& s, double* r, StateGradient* rows) const {
  r[0] = (cos_ - s.R(2, 2)) * inv_sin_;
  if (rows) rows[0].R(2, 2) -= inv_sin_;
}

}  // namespace omnitraj
