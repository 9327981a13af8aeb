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

namespace {

// The homogeneous form R = (w^2 - v.v) I + 2 v v^T + 2 w [v]x: equal to the usual matrix on
// unit quaternions, and quadratic, so its adjoint is short.
Mat3 rotation(const Vec4& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Mat3 R;
  R << w * w + x * x - y * y - z * z, 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
      2.0 * (x * y + w * z), w * w - x * x + y * y - z * z, 2.0 * (y * z - w * x),
      2.0 * (x * z - w * y), 2.0 * (y * z + w * x), w * w - x * x - y * y + z * z;
  return R;
}

}  // namespace

void to_state(const Quat& q, AttitudeState& out) {
  out.q = q.v;
  out.R = rotation(q.v);
  out.omega = twice_vec_times_conj(q.d, q.v);
  out.omega_dot = twice_vec_times_conj(q.dd, q.v);
}

void to_state_backward(const Quat& q, const Mat3& gR, const Vec3& g_omega,
                       const Vec3& g_omega_dot, Quat& gq) {
  const double w = q.v[0];
  const Vec3 v = q.v.tail<3>();
  const double tr = gR.trace();
  const Vec3 a(gR(2, 1) - gR(1, 2), gR(0, 2) - gR(2, 0), gR(1, 0) - gR(0, 1));
  gq.v[0] += 2.0 * (w * tr + v.dot(a));
  gq.v.tail<3>() += 2.0 * ((gR + gR.transpose()) * v - tr * v + w * a);

  twice_vec_times_conj_backward(q.d, q.v, g_omega, gq.d, gq.v);
  twice_vec_times_conj_backward(q.dd, q.v, g_omega_dot, gq.dd, gq.v);
}

}  // namespace jet
}  // namespace omnitraj
