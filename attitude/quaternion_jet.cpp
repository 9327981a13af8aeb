#include "attitude/quaternion_jet.hpp"

namespace omnitraj {
namespace jet {

Quat radial(const Taylor3& f, const Taylor3& g, const Vec3& s, const Vec3& ds, const Vec3& dds) {
  const Scalar n = self_dot(s, ds, dds);
  const Scalar F = compose(f, n), G = compose(g, n);
  Quat q;
  q.v << F.v, G.v * s;
  q.d << F.d, G.d * s + G.v * ds;
  q.dd << F.dd, G.dd * s + 2.0 * G.d * ds + G.v * dds;
  return q;
}

void radial_backward(const Taylor3& f, const Taylor3& g, const Vec3& s, const Vec3& ds,
                     const Vec3& dds, const Quat& gq, Vec3& g_s, Vec3& g_ds, Vec3& g_dds) {
  const Scalar n = self_dot(s, ds, dds);
  const Scalar G = compose(g, n);
  const Vec3 a = gq.v.tail<3>(), b = gq.d.tail<3>(), c = gq.dd.tail<3>();

  // Vector part: G s, G' s + G ds, G'' s + 2 G' ds + G dds.
  const Scalar gG{a.dot(s) + b.dot(ds) + c.dot(dds), b.dot(s) + 2.0 * c.dot(ds), c.dot(s)};
  g_s += G.v * a + G.d * b + G.dd * c;
  g_ds += G.v * b + 2.0 * G.d * c;
  g_dds += G.v * c;

  // Both scalars depend on the curve only through n.
  const Scalar gF{gq.v[0], gq.d[0], gq.dd[0]};
  Scalar gn;
  compose_backward(f, n, gF, gn);
  compose_backward(g, n, gG, gn);
  self_dot_backward(s, ds, dds, gn, g_s, g_ds, g_dds);
}

void to_state(const Quat& q, AttitudeState& out) {
  out.q = q.v;
  out.R = rotation(q.v);
  out.omega = twice_vec_times_conj(q.d, q.v);
  out.omega_dot = twice_vec_times_conj(q.dd, q.v);
}

void to_state_backward(const Quat& q, const Mat3& gR, const Vec3& g_omega,
                       const Vec3& g_omega_dot, Quat& gq) {
  rotation_backward(q.v, gR, gq.v);
  twice_vec_times_conj_backward(q.d, q.v, g_omega, gq.d, gq.v);
  twice_vec_times_conj_backward(q.dd, q.v, g_omega_dot, gq.dd, gq.v);
}

}  // namespace jet
}  // namespace omnitraj
