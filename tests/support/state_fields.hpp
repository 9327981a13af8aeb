// Every scalar of a sampled state that a term may read, by index (p, v, a, j, R row by row,
// omega, omega_dot: 27 in all), for finite-difference checks of state gradients.
#pragma once

#include "state/sample_state.hpp"

namespace omnitraj::testing {

inline constexpr int kStateFields = 27;

inline double& field(SampleState& s, int k) {
  if (k < 3) return s.p[k];
  if (k < 6) return s.v[k - 3];
  if (k < 9) return s.a[k - 6];
  if (k < 12) return s.j[k - 9];
  if (k < 21) return s.R((k - 12) / 3, (k - 12) % 3);
  if (k < 24) return s.omega[k - 21];
  return s.omega_dot[k - 24];
}

// The same index into a gradient.
inline double field(const StateGradient& g, int k) {
  if (k < 3) return g.p[k];
  if (k < 6) return g.v[k - 3];
  if (k < 9) return g.a[k - 6];
  if (k < 12) return g.j[k - 9];
  if (k < 21) return g.R((k - 12) / 3, (k - 12) % 3);
  if (k < 24) return g.omega[k - 21];
  return g.omega_dot[k - 24];
}

inline StateGradient zero_gradient() {
  StateGradient g;
  g.setZero();
  return g;
}

}  // namespace omnitraj::testing
