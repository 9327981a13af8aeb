#include "attitude/euler_zyx.hpp"

#include <cmath>
#include <stdexcept>

#include "attitude/quaternion_jet.hpp"
#include "attitude/quaternion_jet3.hpp"

namespace omnitraj {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
// Below this |cos(pitch)| roll and yaw are numerically one angle; from_quaternion then keeps
// roll at the caller's value (the attitude error this costs is of order this number).
constexpr double kGimbalLock = 1e-9;

// The elementary rotation about body axis `axis` (0 = x, 1 = y, 2 = z) by the angle jet `a`:
// [cos(a/2), sin(a/2) e_axis], each a composition with the half angle.
struct Elementary {
  jet::Scalar h;            // a / 2
  jet::Taylor3 cos_h, sin_h;
  jet::Quat q;
};

Elementary elementary(int axis, double a, double da, double dda) {
  Elementary e;
  e.h = {0.5 * a, 0.5 * da, 0.5 * dda};
  const double c = std::cos(e.h.v), s = std::sin(e.h.v);
  e.cos_h = {c, -s, -c, s};
  e.sin_h = {s, c, -s, -c};
  const jet::Scalar C = jet::compose(e.cos_h, e.h), S = jet::compose(e.sin_h, e.h);
  e.q.v[0] = C.v;
  e.q.d[0] = C.d;
  e.q.dd[0] = C.dd;
  e.q.v[axis + 1] = S.v;
  e.q.d[axis + 1] = S.d;
  e.q.dd[axis + 1] = S.dd;
  return e;
}

// Adds the adjoint of the angle jet (a, a', a'') given the adjoint of e.q.
void elementary_backward(int axis, const Elementary& e, const jet::Quat& gq, double& ga,
                         double& gda, double& gdda) {
  jet::Scalar gh;
  jet::compose_backward(e.cos_h, e.h, {gq.v[0], gq.d[0], gq.dd[0]}, gh);
  jet::compose_backward(e.sin_h, e.h, {gq.v[axis + 1], gq.d[axis + 1], gq.dd[axis + 1]}, gh);
  ga += 0.5 * gh.v;
  gda += 0.5 * gh.d;
  gdda += 0.5 * gh.dd;
}

// The angle equal to `a` modulo 2 pi nearest `target`.
double wrap_near(double a, double target) {
  return a + kTwoPi * std::round((target - a) / kTwoPi);
}

}  // namespace

std::string EulerZyxMap::description() const {
  return "Z-Y-X Euler angles (roll, pitch, yaw), R = Rz(yaw) Ry(pitch) Rx(roll); "
         "gimbal lock at pitch = +-90 deg";
}

namespace {

// What backward needs of forward: the three elementary rotations and the products.
struct Forward {
  Elementary e[3];  // about x (roll), y (pitch), z (yaw)
  jet::Quat zy, q;  // qz (x) qy, and q = zy (x) qx
};

void forward_into(const Vec3& s, const Vec3& ds, const Vec3& dds, Forward& fw) {
  for (int axis = 0; axis < 3; ++axis)
    fw.e[axis] = elementary(axis, s[axis], ds[axis], dds[axis]);
  fw.zy = jet::qmul(fw.e[2].q, fw.e[1].q);
  fw.q = jet::qmul(fw.zy, fw.e[0].q);
}

void backward_from(const Forward& fw, const Mat3& gR, const Vec3& g_omega,
                   const Vec3& g_omega_dot, Vec3& g_s, Vec3& g_ds, Vec3& g_dds) {
  jet::Quat gq, gzy, ge[3];
  jet::to_state_backward(fw.q, gR, g_omega, g_omega_dot, gq);
  jet::qmul_backward(fw.zy, fw.e[0].q, gq, gzy, ge[0]);
  jet::qmul_backward(fw.e[2].q, fw.e[1].q, gzy, ge[2], ge[1]);
  for (int axis = 0; axis < 3; ++axis)
    elementary_backward(axis, fw.e[axis], ge[axis], g_s[axis], g_ds[axis], g_dds[axis]);
}

}  // namespace

void EulerZyxMap::forward(const Vec3& s, const Vec3& ds, const Vec3& dds,
                          AttitudeState& out) const {
  Forward fw;
  forward_into(s, ds, dds, fw);
  jet::to_state(fw.q, out);
}

void EulerZyxMap::backward(const Vec3& s, const Vec3& ds, const Vec3& dds, const Mat3& gR,
                           const Vec3& g_omega, const Vec3& g_omega_dot, Vec3& g_s, Vec3& g_ds,
                           Vec3& g_dds) const {
  Forward fw;
  forward_into(s, ds, dds, fw);
  backward_from(fw, gR, g_omega, g_omega_dot, g_s, g_ds, g_dds);
}

void EulerZyxMap::forward_cached(const Vec3& s, const Vec3& ds, const Vec3& dds,
                                 AttitudeState& out, AttitudeCache& cache) const {
  Forward fw;
  forward_into(s, ds, dds, fw);
  jet::to_state(fw.q, out);
  cache.put(fw);
}

void EulerZyxMap::backward_cached(const AttitudeCache& cache, const Vec3& /*s*/,
                                  const Vec3& /*ds*/, const Vec3& /*dds*/, const Mat3& gR,
                                  const Vec3& g_omega, const Vec3& g_omega_dot, Vec3& g_s,
                                  Vec3& g_ds, Vec3& g_dds) const {
  backward_from(cache.get<Forward>(), gR, g_omega, g_omega_dot, g_s, g_ds, g_dds);
}

namespace {

// The same rotations and products to third order, for the angular jerk (recomputed in the
// reverse pass: the terms that need it are few and cheap next to the allocation they feed).
struct Forward3 {
  jet3::Scalar h[3];            // the half angles
  jet3::Taylor4 cos_h[3], sin_h[3];
  jet3::Quat e[3], zy, q;
};

void forward3_into(const Vec3& s, const Vec3& ds, const Vec3& dds, const Vec3& ddds,
                   Forward3& fw) {
  for (int axis = 0; axis < 3; ++axis) {
    const jet3::Scalar h{0.5 * s[axis], 0.5 * ds[axis], 0.5 * dds[axis], 0.5 * ddds[axis]};
    const double c = std::cos(h.v), sn = std::sin(h.v);
    fw.h[axis] = h;
    fw.cos_h[axis] = {c, -sn, -c, sn, c};
    fw.sin_h[axis] = {sn, c, -sn, -c, sn};
    const jet3::Scalar C = jet3::compose(fw.cos_h[axis], h), S = jet3::compose(fw.sin_h[axis], h);
    jet3::Quat& e = fw.e[axis];
    e.v[0] = C.v, e.d[0] = C.d, e.dd[0] = C.dd, e.ddd[0] = C.ddd;
    e.v[axis + 1] = S.v, e.d[axis + 1] = S.d, e.dd[axis + 1] = S.dd, e.ddd[axis + 1] = S.ddd;
  }
  fw.zy = jet3::qmul(fw.e[2], fw.e[1]);
  fw.q = jet3::qmul(fw.zy, fw.e[0]);
}

}  // namespace

void EulerZyxMap::forward_jerk(const Vec3& s, const Vec3& ds, const Vec3& dds, const Vec3& ddds,
                               AttitudeState& out, Vec3& omega_ddot) const {
  Forward3 fw;
  forward3_into(s, ds, dds, ddds, fw);
  jet3::to_state(fw.q, out, omega_ddot);
}

void EulerZyxMap::backward_jerk(const Vec3& s, const Vec3& ds, const Vec3& dds,
                                const Vec3& ddds, const Mat3& gR, const Vec3& g_omega,
                                const Vec3& g_omega_dot, const Vec3& g_omega_ddot, Vec3& g_s,
                                Vec3& g_ds, Vec3& g_dds, Vec3& g_ddds) const {
  Forward3 fw;
  forward3_into(s, ds, dds, ddds, fw);
  jet3::Quat gq, gzy, ge[3];
  jet3::to_state_backward(fw.q, gR, g_omega, g_omega_dot, g_omega_ddot, gq);
  jet3::qmul_backward(fw.zy, fw.e[0], gq, gzy, ge[0]);
  jet3::qmul_backward(fw.e[2], fw.e[1], gzy, ge[2], ge[1]);
  for (int axis = 0; axis < 3; ++axis) {
    const jet3::Quat& g = ge[axis];
    jet3::Scalar gh;
    jet3::compose_backward(fw.cos_h[axis], fw.h[axis], {g.v[0], g.d[0], g.dd[0], g.ddd[0]}, gh);
    jet3::compose_backward(fw.sin_h[axis], fw.h[axis],
                           {g.v[axis + 1], g.d[axis + 1], g.dd[axis + 1], g.ddd[axis + 1]}, gh);
    g_s[axis] += 0.5 * gh.v;
    g_ds[axis] += 0.5 * gh.d;
    g_dds[axis] += 0.5 * gh.dd;
    g_ddds[axis] += 0.5 * gh.ddd;
  }
}

double EulerZyxMap::angular_speed_bound(const Vec3& /*s*/, const Vec3& ds) const {
  return ds.lpNorm<1>();
}

Vec3 EulerZyxMap::from_quaternion(const Vec4& q_in, const Vec3& near) const {
  const double norm = q_in.norm();
  if (!(norm > 0.0)) throw std::invalid_argument("euler_zyx: zero or invalid quaternion");
  const Vec4 q = q_in / norm;
  const double w = q[0], x = q[1], y = q[2], z = q[3];

  // The entries of R that Z-Y-X angles read: R20 = -sin p, R21 = cos p sin r,
  // R22 = cos p cos r, R10 = cos p sin y, R00 = cos p cos y.
  const double r00 = w * w + x * x - y * y - z * z, r10 = 2.0 * (x * y + w * z);
  const double r20 = 2.0 * (x * z - w * y), r21 = 2.0 * (y * z + w * x);
  const double r22 = w * w - x * x - y * y + z * z;
  const double cp = std::hypot(r00, r10);
  const double pitch = std::atan2(-r20, cp);

  // Both pitch branches: (r, p, y) and (r + pi, pi - p, y + pi) give the same attitude.
  const double p1 = wrap_near(pitch, near[1]), p2 = wrap_near(kPi - pitch, near[1]);

  if (cp < kGimbalLock) {
    // R = Rz(yaw - roll) Ry(+90 deg) or Rz(yaw + roll) Ry(-90 deg): only that combination is
    // defined. q is then proportional to qz(c) qy(+-90 deg), which gives c robustly.
    const bool up = -r20 > 0.0;
    const double c = up ? 2.0 * std::atan2(z - x, w + y) : 2.0 * std::atan2(z + x, w - y);
    const double roll = near[0];
    const double p = std::abs(p1 - near[1]) <= std::abs(p2 - near[1]) ? p1 : p2;
    const double yaw = wrap_near(up ? c + roll : c - roll, near[2]);
    return Vec3(roll, p, yaw);
  }

  const double roll = std::atan2(r21, r22), yaw = std::atan2(r10, r00);
  const Vec3 a(wrap_near(roll, near[0]), p1, wrap_near(yaw, near[2]));
  const Vec3 b(wrap_near(roll + kPi, near[0]), p2, wrap_near(yaw + kPi, near[2]));
  return (a - near).squaredNorm() <= (b - near).squaredNorm() ? a : b;
}

double EulerZyxMap::singularity_margin(const Vec3& s) const { return std::abs(std::cos(s[1])); }

double EulerZyxMap::singularity_threshold() const { return std::cos(80.0 * kPi / 180.0); }

std::string EulerZyxMap::singularity_note() const {
  return "|cos(pitch)|: below the threshold pitch is within 10 deg of +-90 deg (gimbal lock)";
}

}  // namespace omnitraj
