// The full flat state at one instant: what the flatness maps (the paper's Psi_x and Psi_u)
// give from the polynomial and its derivatives, in the units and frames of the file formats.
#pragma once

#include "core/types.hpp"

namespace omnitraj {

struct FlatState {
  double t = 0.0;
  Vec3 position, velocity, acceleration, jerk;
  Vec4 attitude;                   // [w, x, y, z]
  Mat3 R;
  Vec3 angular_velocity;           // world frame
  Vec3 angular_acceleration;       // world frame
  Vec3 force;                      // body frame: m R^T (a - g)
  Vec3 torque;                     // body frame: w_b x (J w_b) + J dw_b
  Vec3 sigma;                      // the attitude parameter
};

}  // namespace omnitraj
