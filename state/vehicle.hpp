// The vehicle as the physics sees it: mass, inertia and the convex body shape. Shared by the
// problem statement, the terms (through PenaltyContext), the trajectory's wrench and the simulator.
#pragma once

#include <vector>

#include "core/types.hpp"

namespace omnitraj {

struct Vehicle {
  double mass = 2.0;                                      // kg
  Mat3 inertia = Vec3(0.06, 0.06, 0.1).asDiagonal();      // body frame, kg m^2
  std::vector<Vec3> shape;                                // body-frame vertices, m
};

}  // namespace omnitraj
