// What the attitude-map tests share: a registry with only the built-in maps (so that a test
// plugin's map never joins the parameter list), their names, random vectors, the step for
// differences in sigma and the five-point central difference of a vector function of one
// variable.
#pragma once

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "attitude/attitude_map.hpp"

namespace omnitraj::testing {

inline AttitudeMapRegistry& builtin() {
  static AttitudeMapRegistry* registry = [] {
    auto* r = new AttitudeMapRegistry("attitude map");
    register_builtin_attitude_maps(*r);
    return r;
  }();
  return *registry;
}

inline std::vector<std::string> map_names() {
  std::vector<std::string> names;
  for (const auto& e : builtin().entries()) names.push_back(e.name);
  return names;
}

inline Vec3 random_vec(std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, 1.0);
  return scale * Vec3(n(rng), n(rng), n(rng));
}

// A finite-difference step for sigma at s with the map `map`. Far from the origin the
// stereographic map varies on the length scale |s| (q depends on s / |s|^2 there), so its step
// grows with |s| to keep the rounding error of the difference small; the angle-based maps vary
// on the scale of 1 rad.
inline double sigma_step(const std::string& map, const Vec3& s) {
  return 1e-3 * (map == "stereographic" ? std::max(1.0, s.norm()) : 1.0);
}

// 4th-order central difference.
template <class F>
auto central_difference(F f, double h) -> decltype(f(0.0)) {
  return (-f(2 * h) + 8.0 * f(h) - 8.0 * f(-h) + f(-2 * h)) / (12.0 * h);
}

}  // namespace omnitraj::testing
