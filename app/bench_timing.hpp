// The benches' small arithmetic: milliseconds between two clock readings, the median.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace omnitraj::cli {

using Clock = std::chrono::steady_clock;

inline double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// NaN for no values.
inline double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace omnitraj::cli
