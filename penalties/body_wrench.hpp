// The flatness map Psi_u of an OMAV at one sampled state: the body-frame force
//   f_b = m R^T (a - g),  g = (0, 0, -gravity),
// and torque
//   tau_b = w_b x (J w_b) + J dw_b,  w_b = R^T omega,  dw_b = R^T omega_dot,
// with their vector-Jacobian products, for the terms that limit them (R as a free 3x3 matrix,
// like every state gradient), and the same for their time derivatives.
#pragma once

#include "penalties/penalty.hpp"

namespace omnitraj {

struct RigidBody {
  double mass = 1.0;
  Mat3 inertia = Mat3::Identity();  // body frame, symmetric
  double gravity = 9.81;            // along -z

  static RigidBody of(const PenaltyContext& ctx) {
    return RigidBody{ctx.vehicle.mass, ctx.vehicle.inertia, ctx.gravity};
  }
};

Vec3 body_force(const RigidBody& body, const SampleState& s);
// ADDS (d f_b / d state)^T w to grad (fields a and R).
void add_body_force_vjp(const RigidBody& body, const SampleState& s, const Vec3& w,
                        StateGradient& grad);

Vec3 body_torque(const RigidBody& body, const SampleState& s);
// ADDS (d tau_b / d state)^T w to grad (fields R, omega and omega_dot).
void add_body_torque_vjp(const RigidBody& body, const SampleState& s, const Vec3& w,
                         StateGradient& grad);

// Their time derivatives, for limits on rates of the rotors (R' = [omega]x R, world omega):
//   f_b' = m R^T (j - omega x (a - g)),
//   tau_b' = dw_b x J w_b + w_b x J dw_b + J ddw_b,  ddw_b = R^T (omega_ddot - omega x omega_dot).
Vec3 body_force_rate(const RigidBody& body, const SampleState& s);
// ADDS (d f_b' / d state)^T w to grad (fields a, j, R and omega).
void add_body_force_rate_vjp(const RigidBody& body, const SampleState& s, const Vec3& w,
                             StateGradient& grad);

Vec3 body_torque_rate(const RigidBody& body, const SampleState& s);
// ADDS (d tau_b' / d state)^T w to grad (fields R, omega, omega_dot and omega_ddot).
void add_body_torque_rate_vjp(const RigidBody& body, const SampleState& s, const Vec3& w,
                              StateGradient& grad);

}  // namespace omnitraj
