#include "penalties/body_wrench.hpp"

namespace omnitraj {

Vec3 body_force(const RigidBody& body, const SampleState& s) {
  const Vec3 u = s.a + Vec3(0.0, 0.0, body.gravity);  // a - g
  return body.mass * (s.R.transpose() * u);
}

// f_i = m sum_k R_ki u_k: df/da = m R, d(w . f)/dR_ki = m u_k w_i.
void add_body_force_vjp(const RigidBody& body, const SampleState& s, const Vec3& w,
                        StateGradient& grad) {
  const Vec3 u = s.a + Vec3(0.0, 0.0, body.gravity);
  grad.a.noalias() += body.mass * (s.R * w);
  grad.R.noalias() += body.mass * u * w.transpose();
}

Vec3 body_torque(const RigidBody& body, const SampleState& s) {
  const Vec3 wb = s.R.transpose() * s.omega, dwb = s.R.transpose() * s.omega_dot;
  return wb.cross(body.inertia * wb) + body.inertia * dwb;
}

// tau = h(w_b) + J dw_b with h(w) = w x J w, so dh = [w]x J dw - [J w]x dw and
// (dh/dw)^T v = -J (w x v) + (J w) x v (J symmetric). Then w_b = R^T omega gives
// d/domega = R (.), d/dR = omega (.)^T, and likewise dw_b = R^T omega_dot.
void add_body_torque_vjp(const RigidBody& body, const SampleState& s, const Vec3& w,
                         StateGradient& grad) {
  const Mat3& J = body.inertia;
  const Vec3 wb = s.R.transpose() * s.omega;
  const Vec3 g_wb = -(J * wb.cross(w)) + (J * wb).cross(w);
  const Vec3 g_dwb = J * w;
  grad.omega.noalias() += s.R * g_wb;
  grad.omega_dot.noalias() += s.R * g_dwb;
  grad.R.noalias() += s.omega * g_wb.transpose() + s.omega_dot * g_dwb.transpose();
}

}  // namespace omnitraj
