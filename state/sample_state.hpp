// The sampled physical state that attitude maps, penalty terms and the trajectory share: what
// one sample of the trajectory is (SampleState), the gradient of a cost with respect to it
// (StateGradient) and which parts of it a term reads (StateNeeds).
#pragma once

#include "core/types.hpp"

namespace omnitraj {

// What a term reads besides p, v, a (always available). The core computes the attitude
// quantities only when some enabled term asks for them.
enum StateNeeds : unsigned {
  kNeedAttitude = 1u << 0,            // q, R
  kNeedAngularVelocity = 1u << 1,     // omega (implies attitude)
  kNeedAngularAcceleration = 1u << 2, // omega_dot (implies angular velocity)
  kNeedJerk = 1u << 3,                // j
  // omega_ddot (implies angular acceleration). Only attitude maps with has_angular_jerk() give
  // it; the planner refuses a term that needs it with any other map.
  kNeedAngularJerk = 1u << 4,
};

// One sampled state of the trajectory (world frame, SI units).
struct SampleState {
  double t = 0.0;    // time since the start
  int piece = 0;     // index of the polynomial piece
  int polytope = 0;  // index of the corridor polytope the piece is assigned to
  Vec3 p, v, a, j;
  Vec4 q;            // attitude [w, x, y, z]
  Mat3 R;            // body -> world
  Vec3 omega, omega_dot;
  Vec3 omega_ddot;   // angular jerk d omega_dot / dt, world frame (kNeedAngularJerk)
};

// dcost/dstate for the fields a term uses; the core zeroes it before each sample.
struct StateGradient {
  Vec3 p, v, a, j;
  Mat3 R;
  Vec3 omega, omega_dot, omega_ddot;
  void setZero() {
    p.setZero(); v.setZero(); a.setZero(); j.setZero();
    R.setZero(); omega.setZero(); omega_dot.setZero(); omega_ddot.setZero();
  }
};

}  // namespace omnitraj
