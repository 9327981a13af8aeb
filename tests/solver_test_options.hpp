// The options of a bare minimisation in the solver tests. SolverOptions' defaults are the
// planner's (a 10 s clock, a function tolerance of 1e-5); a test of a minimiser's precision
// asks for no clock and the tolerance it checks against.
#pragma once

#include <limits>

#include "solvers/solver.hpp"

namespace omnitraj {

inline SolverOptions precise_options() {
  SolverOptions o;
  o.time_limit = std::numeric_limits<double>::infinity();
  o.function_tolerance = 1e-9;
  return o;
}

}  // namespace omnitraj
