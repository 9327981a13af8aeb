// Second-order Taylor jets (a value and its first two time derivatives along the trajectory),
// the few arithmetic steps the attitude maps are built from, and the exact reverse mode of each
// step. Every map turns (sigma, sigma', sigma'') into a unit-quaternion jet (q, q', q''); the
// step from that jet to R, omega and omega_dot (and back) is shared by all maps.
//
// Reverse functions ADD into their adjoint outputs, so a map's backward is the forward steps
// read backwards. Everything is fixed-size: nothing here allocates.
#pragma once

#include "attitude/attitude_map.hpp"
#include "core/types.hpp"

namespace omnitraj {
namespace jet {

// A scalar along the curve: x, x', x''.
struct Scalar {
  double v = 0.0, d = 0.0, dd = 0.0;
};

// A quaternion [w, x, y, z] along the curve: q, q', q''.
struct Quat {
  Vec4 v = Vec4::Zero(), d = Vec4::Zero(), dd = Vec4::Zero();
};

// A scalar function's value and first three derivatives at one point (the third is needed
// by the reverse of the second time derivative).
struct Taylor3 {
  double f0, f1, f2, f3;
};

// n = s.s along the curve.
inline Scalar self_dot(const Vec3& s, const Vec3& ds, const Vec3& dds) {
  return {s.dot(s), 2.0 * s.dot(ds), 2.0 * (ds.dot(ds) + s.dot(dds))};
}

inline void self_dot_backward(const Vec3& s, const Vec3& ds, const Vec3& dds, const Scalar& gn,
                              Vec3& g_s, Vec3& g_ds, Vec3& g_dds) {
  g_s += 2.0 * gn.v * s + 2.0 * gn.d * ds + 2.0 * gn.dd * dds;
  g_ds += 2.0 * gn.d * s + 4.0 * gn.dd * ds;
  g_dds += 2.0 * gn.dd * s;
}

// F = f(x) along the curve: (f, f' x', f'' x'^2 + f' x'').
inline Scalar compose(const Taylor3& f, const Scalar& x) {
  return {f.f0, f.f1 * x.d, f.f2 * x.d * x.d + f.f1 * x.dd};
}

inline void compose_backward(const Taylor3& f, const Scalar& x, const Scalar& gF, Scalar& gx) {
  gx.v += gF.v * f.f1 + gF.d * f.f2 * x.d + gF.dd * (f.f3 * x.d * x.d + f.f2 * x.dd);
  gx.d += gF.d * f.f1 + gF.dd * 2.0 * f.f2 * x.d;
  gx.dd += gF.dd * f.f1;
}

// Hamilton product and conjugate of quaternions stored as [w, x, y, z].
inline Vec4 qmul(const Vec4& a, const Vec4& b) {
  return Vec4(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
              a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
              a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
              a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}
inline Vec4 qconj(const Vec4& a) { return Vec4(a[0], -a[1], -a[2], -a[3]); }

// 2 vec(p (x) q*) = 2 (q_w p_v - p_w q_v + q_v x p_v): omega and its derivatives are sums of it.
inline Vec3 twice_vec_times_conj(const Vec4& p, const Vec4& q) {
  const Vec3 pv = p.tail<3>(), qv = q.tail<3>();
  return 2.0 * (q[0] * pv - p[0] * qv + qv.cross(pv));
}

// Adjoint of h = 2 vec(p (x) q*) with respect to both arguments, added to gp and gq.
inline void twice_vec_times_conj_backward(const Vec4& p, const Vec4& q, const Vec3& gh, Vec4& gp,
                                          Vec4& gq) {
  const Vec3 pv = p.tail<3>(), qv = q.tail<3>();
  gp[0] += -2.0 * qv.dot(gh);
  gp.tail<3>() += 2.0 * (q[0] * gh - qv.cross(gh));
  gq[0] += 2.0 * pv.dot(gh);
  gq.tail<3>() += 2.0 * (pv.cross(gh) - p[0] * gh);
}

// The homogeneous form R = (w^2 - v.v) I + 2 v v^T + 2 w [v]x: equal to the usual matrix on
// unit quaternions, and quadratic, so its adjoint is short.
inline Mat3 rotation(const Vec4& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Mat3 R;
  R << w * w + x * x - y * y - z * z, 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
      2.0 * (x * y + w * z), w * w - x * x + y * y - z * z, 2.0 * (y * z - w * x),
      2.0 * (x * z - w * y), 2.0 * (y * z + w * x), w * w - x * x - y * y + z * z;
  return R;
}

// Adjoint of rotation(): ADDS dL/dq to gq given dL/dR.
inline void rotation_backward(const Vec4& q, const Mat3& gR, Vec4& gq) {
  const double w = q[0];
  const Vec3 v = q.tail<3>();
  const double tr = gR.trace();
  const Vec3 a(gR(2, 1) - gR(1, 2), gR(0, 2) - gR(2, 0), gR(1, 0) - gR(0, 1));
  gq[0] += 2.0 * (w * tr + v.dot(a));
  gq.tail<3>() += 2.0 * ((gR + gR.transpose()) * v - tr * v + w * a);
}

// A "radial" quaternion q = [f(n), g(n) s] with n = s.s, the shape shared by the stereographic
// projection and the exponential map. f and g are evaluated at n = s.s by the caller.
Quat radial(const Taylor3& f, const Taylor3& g, const Vec3& s, const Vec3& ds, const Vec3& dds);

void radial_backward(const Taylor3& f, const Taylor3& g, const Vec3& s, const Vec3& ds,
                     const Vec3& dds, const Quat& gq, Vec3& g_s, Vec3& g_ds, Vec3& g_dds);

// The shared last step, for a jet of a unit-quaternion curve:
//   R = R(q), omega = 2 vec(q' (x) q*), omega_dot = 2 vec(q'' (x) q*)
// (d/dt of q' (x) q* adds q' (x) q'*, which is real, so omega_dot needs no other term).
void to_state(const Quat& q, AttitudeState& out);

// Adjoint of to_state: ADDS dL/dq, dL/dq', dL/dq'' to gq.
void to_state_backward(const Quat& q, const Mat3& gR, const Vec3& g_omega,
                       const Vec3& g_omega_dot, Quat& gq);

// A radial map's forward pass as its reverse needs it (the stereographic and exponential maps
// keep it in their AttitudeCache): the scalars f, g at n = s.s and the quaternion jet.
struct RadialPass {
  Taylor3 f, g;
  Quat q;
};

// The reverse of (s, s', s'') -> (R, omega, omega_dot) for a radial map, from its forward pass:
// ADDS to g_s, g_ds, g_dds.
inline void radial_pass_backward(const RadialPass& p, const Vec3& s, const Vec3& ds,
                                 const Vec3& dds, const Mat3& gR, const Vec3& g_omega,
                                 const Vec3& g_omega_dot, Vec3& g_s, Vec3& g_ds, Vec3& g_dds) {
  Quat gq;
  to_state_backward(p.q, gR, g_omega, g_omega_dot, gq);
  radial_backward(p.f, p.g, s, ds, dds, gq, g_s, g_ds, g_dds);
}

}  // namespace jet
}  // namespace omnitraj
