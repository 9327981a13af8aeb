// A point of a problem's decision space where every term is active, and the objective's
// gradient there against finite differences: shared by the tests of the objective's weights,
// refinement and allocations.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "planner/planner.hpp"
#include "verify/finite_difference.hpp"

namespace omnitraj::testing {

// The initial guess with N(0, 0.05) noise (seeded) and every duration shortened by 0, 0.1,
// ..., 2 until each term has a positive cost; a failure, and the initial guess, when none is.
inline VecX active_point(Planner& planner, unsigned seed) {
  TrajectoryObjective& f = planner.objective();
  const auto& L = planner.model().layout;
  VecX g(L.dimension);
  for (double speed_up = 0.0; speed_up <= 2.0; speed_up += 0.1) {
    VecX x = planner.initial_guess();
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.05);
    for (int i = 0; i < x.size(); ++i) x[i] += noise(rng);
    for (int i = 0; i < L.pieces; ++i) x[L.tau_offset + i] -= speed_up;
    f.evaluate(x, g);
    bool all = true;
    for (double t : f.parts().terms) all = all && t > 0.0;
    if (all) return x;
  }
  ADD_FAILURE() << "could not make every term active";
  return planner.initial_guess();
}

// Every component of f's gradient at x against the five-point difference at h = 1e-4
// relative: within 1e-5 relative plus the rounding of |f| (6 eps |f| / h; objective_test.cpp
// says why).
inline void expect_gradient_matches_differences(TrajectoryObjective& f, const VecX& x) {
  VecX g(x.size()), scratch(x.size());
  const double f0 = f.evaluate(x, g);
  for (int i = 0; i < x.size(); ++i) {
    const double h = 1e-4 * std::max(1.0, std::abs(x[i]));
    auto along = [&](double xi) {
      VecX y = x;
      y[i] = xi;
      return f.evaluate(y, scratch);
    };
    const double fd = five_point(along, x[i], h);
    const double rounding = 6 * std::numeric_limits<double>::epsilon() * std::abs(f0) / h;
    const double scale = std::max({1.0, std::abs(fd), std::abs(g[i])});
    EXPECT_LT(std::abs(fd - g[i]), 1e-5 * scale + rounding)
        << "variable " << i << ": analytic " << g[i] << " vs " << fd;
  }
}

}  // namespace omnitraj::testing
