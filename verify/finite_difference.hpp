// Central differences for gradient tests. The five-point stencil keeps the truncation error
// O(h^4), so a moderate step (1e-4 relative) can be used and rounding stays small even where
// the cost is large (the penalties are cubic, so costs of 1e9 are common in tests).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>

namespace omnitraj::testing {

inline double five_point(const std::function<double(double)>& f, double x, double h) {
  return (8.0 * (f(x + h) - f(x - h)) - (f(x + 2 * h) - f(x - 2 * h))) / (12.0 * h);
}

// Richardson extrapolation of the five-point rule (h and h/2): truncation O(h^6), for slopes
// that are small differences of large contributions (where the h^4 term still shows).
inline double extrapolated(const std::function<double(double)>& f, double x, double h) {
  return (16.0 * five_point(f, x, h / 2) - five_point(f, x, h)) / 15.0;
}

// |a - b| relative to the larger magnitude (and to 1, for entries that are near zero).
inline double relative_error(double analytic, double numeric) {
  return std::abs(analytic - numeric) / std::max({1.0, std::abs(analytic), std::abs(numeric)});
}

}  // namespace omnitraj::testing
