// Bounds on a trajectory's state over a time interval, as the certificate between samples
// (problem/certificate.hpp) computes them from the polynomial pieces: every state in the
// interval has |v| <= speed, |a| <= acceleration, |j| <= jerk and |omega| <= angular_speed.
// A bound that is not known is +infinity.
#pragma once

#include <limits>

namespace omnitraj {

struct StateBounds {
  static constexpr double kUnknown = std::numeric_limits<double>::infinity();
  double t0 = 0.0, t1 = 0.0;  // the interval, s since the start
  int piece = 0, polytope = 0;
  double speed = kUnknown;          // m/s
  double acceleration = kUnknown;   // m/s^2
  double jerk = kUnknown;           // m/s^3
  double angular_speed = kUnknown;  // rad/s
};

}  // namespace omnitraj
