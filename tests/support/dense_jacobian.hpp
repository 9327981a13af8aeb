// The constrained form's residuals and its sparse Jacobian laid out densely, for comparing
// with differences column by column.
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

}  // namespace omnitraj::testing
