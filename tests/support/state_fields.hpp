// Every scalar of a sampled state that a term may read, by index (p, v, a, j, R row by row,
// omega, omega_dot, omega_ddot: 30 in all), for finite-difference checks of state gradients. The indexing
// is the gradient checker's own (verify/gradient_checker.hpp), so the tests perturb exactly
// what the checker that plugin authors use perturbs.
#pragma once

#include "state/sample_state.hpp"
#include "verify/gradient_checker.hpp"

namespace omnitraj::testing {

using gradient_check_detail::field;
using gradient_check_detail::kStateFields;

inline StateGradient zero_gradient() {
  StateGradient g;
  g.setZero();
  return g;
}

}  // namespace omnitraj::testing
