// The constrained form's residuals and its sparse Jacobian laid out densely, and the
// five-point central difference of all residuals along one variable, for comparing the two
// column by column.
#pragma once

#include <vector>

#include <gtest/gtest.h>

#include "problem/constraint_problem.hpp"

namespace omnitraj::testing {

inline void dense_jacobian(ConstraintProblem& problem, const VecX& x, VecX& c, MatX& J) {
  const int m = problem.constraint_count(), n = problem.dimension();
  std::vector<double> values(problem.jacobian_columns().size());
  c.resize(m);
  ASSERT_TRUE(problem.constraints(x, c, values.data()));
  J = MatX::Zero(m, n);
  const auto& start = problem.jacobian_row_start();
  const auto& cols = problem.jacobian_columns();
  for (int r = 0; r < m; ++r)
    for (int e = start[r]; e < start[r + 1]; ++e) J(r, cols[e]) = values[e];
}

// d c / d x_i by the five-point stencil at step h (truncation O(h^4)), every row at once.
inline VecX difference_column(ConstraintProblem& problem, const VecX& x, int i, double h) {
  auto at = [&](double v) {
    VecX y = x;
    y[i] = v;
    VecX out(problem.constraint_count());
    EXPECT_TRUE(problem.constraints(y, out, nullptr));
    return out;
  };
  return (8.0 * (at(x[i] + h) - at(x[i] - h)) - (at(x[i] + 2 * h) - at(x[i] - 2 * h))) / (12 * h);
}

}  // namespace omnitraj::testing
