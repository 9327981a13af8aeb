#include "attitude/quaternion_jet3.hpp"

namespace omnitraj {
namespace jet3 {

Quat radial(const Taylor4& f, const Taylor4& g, const Vec3& s, const Vec3& ds, const Vec3& dds,
            const Vec3& ddds) {
  const Scalar n = self_dot(s, ds, dds, ddds);
  const Scalar F = compose(f, n), G = compose(g, n);
  Quat q;
  q.v << F.v, G.v * s;
  q.d << F.d, G.d * s + G.v * ds;
  q.dd << F.dd, G.dd * s + 2.0 * G.d * ds + G.v * dds;
  q.ddd << F.ddd, G.ddd * s + 3.0 * (G.dd * ds + G.d * dds) + G.v * ddds;
  return q;
}

void radial_backward(const Taylor4& f, const Taylor4& g, const Vec3& s, const Vec3& ds,
                     const Vec3& dds, const Vec3& ddds, const Quat& gq, Vec3& g_s, Vec3& g_ds,
                     Vec3& g_dds, Vec3& g_ddds) {
  const Scalar n = self_dot(s, ds, dds, ddds);
  const Scalar G = compose(g, n);
  const Vec3 a = gq.v.tail<3>(), b = gq.d.tail<3>(), c = gq.dd.tail<3>(), e = gq.ddd.tail<3>();

  // The vector part, G s and its three derivatives, is bilinear in the jets of G and s.
  const Scalar gG{a.dot(s) + b.dot(ds) + c.dot(dds) + e.dot(ddds),
                  b.dot(s) + 2.0 * c.dot(ds) + 3.0 * e.dot(dds), c.dot(s) + 3.0 * e.dot(ds),
                  e.dot(s)};
  g_s += G.v * a + G.d * b + G.dd * c + G.ddd * e;
  g_ds += G.v * b + 2.0 * G.d * c + 3.0 * G.dd * e;
  g_dds += G.v * c + 3.0 * G.d * e;
  g_ddds += G.v * e;

  const Scalar gF{gq.v[0], gq.d[0], gq.dd[0], gq.ddd[0]};
  Scalar gn;
  compose_backward(f, n, gF, gn);
  compose_backward(g, n, gG, gn);
  self_dot_backward(s, ds, dds, ddds, gn, g_s, g_ds, g_dds, g_ddds);
}

void to_state(const Quat& q, AttitudeState& out, Vec3& omega_ddot) {
  jet::to_state(q.second_order(), out);
  omega_ddot = jet::twice_vec_times_conj(q.ddd, q.v) + jet::twice_vec_times_conj(q.dd, q.d);
}

void to_state_backward(const Quat& q, const Mat3& gR, const Vec3& g_omega,
                       const Vec3& g_omega_dot, const Vec3& g_omega_ddot, Quat& gq) {
  jet::Quat g2{gq.v, gq.d, gq.dd};
  jet::to_state_backward(q.second_order(), gR, g_omega, g_omega_dot, g2);
  gq.v = g2.v, gq.d = g2.d, gq.dd = g2.dd;
  jet::twice_vec_times_conj_backward(q.ddd, q.v, g_omega_ddot, gq.ddd, gq.v);
  jet::twice_vec_times_conj_backward(q.dd, q.d, g_omega_ddot, gq.dd, gq.d);
}

void radial_forward3(const Taylor4& f, const Taylor4& g, const SigmaJet& j, AttitudeState& out) {
  to_state(radial(f, g, j.s, j.ds, j.dds, j.ddds), out, out.omega_ddot);
}

void radial_backward3(const Taylor4& f, const Taylor4& g, const SigmaJet& j,
                      const AttitudeAdjoint& a, SigmaJet& out) {
  Quat gq;
  to_state_backward(radial(f, g, j.s, j.ds, j.dds, j.ddds), a.R, a.omega, a.omega_dot,
                    a.omega_ddot, gq);
  radial_backward(f, g, j.s, j.ds, j.dds, j.ddds, gq, out.s, out.ds, out.dds, out.ddds);
}

}  // namespace jet3
}  // namespace omnitraj
