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

Vec3 body_force_rate(const RigidBody& body, const SampleState& s) {
  const Vec3 u = s.a + Vec3(0.0, 0.0, body.gravity);
  return body.mass * (s.R.transpose() * (s.j - s.omega.cross(u)));
}

// f' = m R^T e with e = j - omega x u: d/dR = m e w^T; with r = m R w, d/de = r, and
// -(omega x u) . r = -omega . (u x r) = -u . (r x omega).
void add_body_force_rate_vjp(const RigidBody& body, const SampleState& s, const Vec3& w,
                             StateGradient& grad) {
  const Vec3 u = s.a + Vec3(0.0, 0.0, body.gravity);
  const Vec3 e = s.j - s.omega.cross(u);
  const Vec3 r = body.mass * (s.R * w);
  grad.R.noalias() += body.mass * e * w.transpose();
  grad.j += r;
  grad.omega -= u.cross(r);
  grad.a -= r.cross(s.omega);
}

Vec3 body_torque_rate(const RigidBody& body, const SampleState& s) {
  const Mat3& J = body.inertia;
  const Vec3 wb = s.R.transpose() * s.omega, dwb = s.R.transpose() * s.omega_dot;
  const Vec3 ddwb = s.R.transpose() * (s.omega_ddot - s.omega.cross(s.omega_dot));
  return dwb.cross(J * wb) + wb.cross(J * dwb) + J * ddwb;
}

// With (x cross y) . v = x . (y cross v) = y . (v cross x) per product and J symmetric:
//   d/d dw_b = (J w_b) x v + J (v x w_b),  d/d w_b = J (v x dw_b) + (J dw_b) x v,
//   d/d ddw_b = J v; then each body vector R^T x gives d/dx = R (.) and d/dR = x (.)^T, and
// -(omega x omega_dot) . r = -omega . (omega_dot x r) = -omega_dot . (r x omega).
void add_body_torque_rate_vjp(const RigidBody& body, const SampleState& s, const Vec3& w,
                              StateGradient& grad) {
  const Mat3& J = body.inertia;
  const Vec3 wb = s.R.transpose() * s.omega, dwb = s.R.transpose() * s.omega_dot;
  const Vec3 h = s.omega_ddot - s.omega.cross(s.omega_dot);
  const Vec3 g_dwb = (J * wb).cross(w) + J * w.cross(wb);
  const Vec3 g_wb = J * w.cross(dwb) + (J * dwb).cross(w);
  const Vec3 g_ddwb = J * w;
  const Vec3 r = s.R * g_ddwb;
  grad.R.noalias() +=
      s.omega * g_wb.transpose() + s.omega_dot * g_dwb.transpose() + h * g_ddwb.transpose();
  grad.omega += s.R * g_wb - s.omega_dot.cross(r);
  grad.omega_dot += s.R * g_dwb - r.cross(s.omega);
  grad.omega_ddot += r;
}

}  // namespace omnitraj
