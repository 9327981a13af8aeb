// Third-order Taylor jets: the steps of quaternion_jet.hpp carried one time derivative further,
// for the angular jerk that terms on rates of the body torque read (kNeedAngularJerk):
//   omega'' = d/dt 2 vec(q'' (x) q*) = 2 vec(q''' (x) q* + q'' (x) q'*)
// (the remaining q' (x) q''* has the opposite vector part of q'' (x) q'*, so one of the two
// q'' (x) q'* terms is left). Kept apart from the second-order jets, which every evaluation
// runs, so that path stays as lean as it is. Reverse functions ADD, as there.
#pragma once

#include "attitude/quaternion_jet.hpp"

namespace omnitraj {
namespace jet3 {

// x, x', x'', x'''.
struct Scalar {
  double v = 0.0, d = 0.0, dd = 0.0, ddd = 0.0;
};

struct Quat {
  Vec4 v = Vec4::Zero(), d = Vec4::Zero(), dd = Vec4::Zero(), ddd = Vec4::Zero();
  jet::Quat second_order() const { return {v, d, dd}; }
};

// A scalar function's value and first four derivatives (the fourth for the reverse of the third
// time derivative).
struct Taylor4 {
  double f0, f1, f2, f3, f4;
  jet::Taylor3 third_order() const { return {f0, f1, f2, f3}; }
};

// n = s.s along the curve.
inline Scalar self_dot(const Vec3& s, const Vec3& ds, const Vec3& dds, const Vec3& ddds) {
  return {s.dot(s), 2.0 * s.dot(ds), 2.0 * (ds.dot(ds) + s.dot(dds)),
          2.0 * (3.0 * ds.dot(dds) + s.dot(ddds))};
}

inline void self_dot_backward(const Vec3& s, const Vec3& ds, const Vec3& dds, const Vec3& ddds,
                              const Scalar& gn, Vec3& g_s, Vec3& g_ds, Vec3& g_dds,
                              Vec3& g_ddds) {
  g_s += 2.0 * (gn.v * s + gn.d * ds + gn.dd * dds + gn.ddd * ddds);
  g_ds += 2.0 * gn.d * s + 4.0 * gn.dd * ds + 6.0 * gn.ddd * dds;
  g_dds += 2.0 * gn.dd * s + 6.0 * gn.ddd * ds;
  g_ddds += 2.0 * gn.ddd * s;
}

// F = f(x) along the curve (Faa di Bruno to third order).
inline Scalar compose(const Taylor4& f, const Scalar& x) {
  return {f.f0, f.f1 * x.d, f.f2 * x.d * x.d + f.f1 * x.dd,
          f.f3 * x.d * x.d * x.d + 3.0 * f.f2 * x.d * x.dd + f.f1 * x.ddd};
}

inline void compose_backward(const Taylor4& f, const Scalar& x, const Scalar& gF, Scalar& gx) {
  const double d = x.d, dd = x.dd, ddd = x.ddd;
  gx.v += gF.v * f.f1 + gF.d * f.f2 * d + gF.dd * (f.f3 * d * d + f.f2 * dd) +
          gF.ddd * (f.f4 * d * d * d + 3.0 * f.f3 * d * dd + f.f2 * ddd);
  gx.d += gF.d * f.f1 + gF.dd * 2.0 * f.f2 * d + gF.ddd * 3.0 * (f.f3 * d * d + f.f2 * dd);
  gx.dd += gF.dd * f.f1 + gF.ddd * 3.0 * f.f2 * d;
  gx.ddd += gF.ddd * f.f1;
}

// P = A (x) B along the curve (Leibniz rule).
inline Quat qmul(const Quat& a, const Quat& b) {
  using jet::qmul;
  Quat p;
  p.v = qmul(a.v, b.v);
  p.d = qmul(a.d, b.v) + qmul(a.v, b.d);
  p.dd = qmul(a.dd, b.v) + 2.0 * qmul(a.d, b.d) + qmul(a.v, b.dd);
  p.ddd = qmul(a.ddd, b.v) + 3.0 * (qmul(a.dd, b.d) + qmul(a.d, b.dd)) + qmul(a.v, b.ddd);
  return p;
}

// The transposes of b -> a (x) b and a -> a (x) b are b -> a* (x) b and a -> a (x) b*, for
// any (not only unit) quaternions.
inline void qmul_backward(const Quat& a, const Quat& b, const Quat& gp, Quat& ga, Quat& gb) {
  using jet::qconj;
  using jet::qmul;
  const Vec4 a0 = qconj(a.v), a1 = qconj(a.d), a2 = qconj(a.dd), a3 = qconj(a.ddd);
  const Vec4 b0 = qconj(b.v), b1 = qconj(b.d), b2 = qconj(b.dd), b3 = qconj(b.ddd);
  ga.v += qmul(gp.v, b0) + qmul(gp.d, b1) + qmul(gp.dd, b2) + qmul(gp.ddd, b3);
  ga.d += qmul(gp.d, b0) + 2.0 * qmul(gp.dd, b1) + 3.0 * qmul(gp.ddd, b2);
  ga.dd += qmul(gp.dd, b0) + 3.0 * qmul(gp.ddd, b1);
  ga.ddd += qmul(gp.ddd, b0);
  gb.v += qmul(a0, gp.v) + qmul(a1, gp.d) + qmul(a2, gp.dd) + qmul(a3, gp.ddd);
  gb.d += qmul(a0, gp.d) + 2.0 * qmul(a1, gp.dd) + 3.0 * qmul(a2, gp.ddd);
  gb.dd += qmul(a0, gp.dd) + 3.0 * qmul(a1, gp.ddd);
  gb.ddd += qmul(a0, gp.ddd);
}

// The radial quaternion [f(n), g(n) s], n = s.s (as jet::radial), to third order.
Quat radial(const Taylor4& f, const Taylor4& g, const Vec3& s, const Vec3& ds, const Vec3& dds,
            const Vec3& ddds);
void radial_backward(const Taylor4& f, const Taylor4& g, const Vec3& s, const Vec3& ds,
                     const Vec3& dds, const Vec3& ddds, const Quat& gq, Vec3& g_s, Vec3& g_ds,
                     Vec3& g_dds, Vec3& g_ddds);

// jet::to_state plus omega'' (see the top of this file), for a unit-quaternion curve.
void to_state(const Quat& q, AttitudeState& out, Vec3& omega_ddot);
void to_state_backward(const Quat& q, const Mat3& gR, const Vec3& g_omega,
                       const Vec3& g_omega_dot, const Vec3& g_omega_ddot, Quat& gq);

// A radial map's third-order passes (AttitudeMap::forward and backward at
// AttitudeOrder::third) from the jets of its scalars f and g: radial() then to_state(), and
// back (ADDING into out).
void radial_forward3(const Taylor4& f, const Taylor4& g, const SigmaJet& jet, AttitudeState& out);
void radial_backward3(const Taylor4& f, const Taylor4& g, const SigmaJet& jet,
                      const AttitudeAdjoint& adjoint, SigmaJet& out);

}  // namespace jet3
}  // namespace omnitraj
