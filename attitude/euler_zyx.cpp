#include "attitude/euler_zyx.hpp"

#include <cmath>
#include <stdexcept>

#include "attitude/map_passes.hpp"
#include "attitude/quaternion_jet.hpp"
#include "attitude/quaternion_jet3.hpp"

namespace omnitraj {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
// Below this |cos(pitch)| roll and yaw are numerically one angle; from_quaternion then keeps
// roll at the caller's value (the attitude error this costs is of order this number).
constexpr double kGimbalLock = 1e-9;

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

// The second order in closed form. With e1 = Rz(yaw) Ry(pitch) e_x, e2 = Rz(yaw) e_y and
// e3 = e_z, the world angular velocity is omega = roll' e1 + pitch' e2 + yaw' e3, so
//   omega_dot = roll'' e1 + pitch'' e2 + yaw'' e3
//             + roll' (pitch' de1/dpitch + yaw' de1/dyaw) + pitch' yaw' de2/dyaw,
// and dR/d(angle) = [e]x R for the matching axis e, so the adjoint of R reaches the angles as
// e . axial(gR R^T). (A jet of the three elementary quaternions and their products gives the
// same numbers at several times the work.)
struct Forward {
  Mat3 R;
  double cp, sp, cy, sy;  // cos and sin of pitch and yaw
};

// e1, e2 and their derivatives in pitch (p) and yaw (y), from cos and sin of both; forward
// and backward both read them (the cache keeps the four numbers, not the vectors).
struct Axes {
  Vec3 e1, e2, e1p, e1y, e2y;
  Axes(double cp, double sp, double cy, double sy)
      : e1(cp * cy, cp * sy, -sp), e2(-sy, cy, 0.0), e1p(-sp * cy, -sp * sy, -cp),
        e1y(-cp * sy, cp * cy, 0.0), e2y(-cy, -sy, 0.0) {}
};

void forward_into(const Vec3& s, const Vec3& ds, const Vec3& dds, Forward& fw,
                  AttitudeState& out) {
  // q = qz(yaw) (x) qy(pitch) (x) qx(roll), from the half angles.
  const double cr = std::cos(0.5 * s[0]), sr = std::sin(0.5 * s[0]);
  const double cph = std::cos(0.5 * s[1]), sph = std::sin(0.5 * s[1]);
  const double cyh = std::cos(0.5 * s[2]), syh = std::sin(0.5 * s[2]);
  const double w = cr * cph * cyh + sr * sph * syh, x = sr * cph * cyh - cr * sph * syh,
               y = cr * sph * cyh + sr * cph * syh, z = cr * cph * syh - sr * sph * cyh;
  out.q << w, x, y, z;
  fw.R = jet::rotation(out.q);  // as jet::to_state writes it for the other maps
  out.R = fw.R;
  // The full angles from the half ones.
  const double cp = cph * cph - sph * sph, sp = 2.0 * sph * cph;
  const double cy = cyh * cyh - syh * syh, sy = 2.0 * syh * cyh;
  fw.cp = cp, fw.sp = sp, fw.cy = cy, fw.sy = sy;
  const Axes ax(cp, sp, cy, sy);
  const Vec3 &e1 = ax.e1, &e2 = ax.e2, &e1p = ax.e1p, &e1y = ax.e1y, &e2y = ax.e2y;
  out.omega = ds[0] * e1 + ds[1] * e2;
  out.omega[2] += ds[2];
  out.omega_dot = dds[0] * e1 + dds[1] * e2 + ds[0] * (ds[1] * e1p + ds[2] * e1y) +
                  (ds[1] * ds[2]) * e2y;
  out.omega_dot[2] += dds[2];
}

void backward_from(const Forward& fw, const Vec3& ds, const Vec3& dds, const Mat3& gR,
                   const Vec3& gw, const Vec3& gd, Vec3& g_s, Vec3& g_ds, Vec3& g_dds) {
  const double cp = fw.cp, sp = fw.sp, cy = fw.cy, sy = fw.sy;
  const Axes ax(cp, sp, cy, sy);
  const Vec3 &e1 = ax.e1, &e2 = ax.e2, &e1p = ax.e1p, &e1y = ax.e1y, &e2y = ax.e2y;
  // Second derivatives: d2e1/dpitch2 = -e1, d2e2/dyaw2 = -e2.
  const Vec3 e1py(sp * sy, -sp * cy, 0.0), e1yy(-cp * cy, -cp * sy, 0.0);
  const double r = ds[0], p = ds[1], y = ds[2];

  // omega_dot's linear part in the second derivatives.
  g_dds[0] += gd.dot(e1);
  g_dds[1] += gd.dot(e2);
  g_dds[2] += gd[2];
  // The rates: omega is linear in them, omega_dot bilinear.
  g_ds[0] += gw.dot(e1) + gd.dot(p * e1p + y * e1y);
  g_ds[1] += gw.dot(e2) + gd.dot(r * e1p + y * e2y);
  g_ds[2] += gw[2] + gd.dot(r * e1y + p * e2y);
  // The angles through omega and omega_dot (which do not depend on roll) ...
  g_s[1] += gw.dot(r * e1p) + gd.dot(dds[0] * e1p - (r * p) * e1 + (r * y) * e1py);
  g_s[2] += gw.dot(r * e1y + p * e2y) +
            gd.dot(dds[0] * e1y + dds[1] * e2y + (r * p) * e1py + (r * y) * e1yy - (p * y) * e2);
  // ... and through R: axial(gR R^T), whose entries are differences of row products.
  const Mat3& R = fw.R;
  const Vec3 a(gR.row(2).dot(R.row(1)) - gR.row(1).dot(R.row(2)),
               gR.row(0).dot(R.row(2)) - gR.row(2).dot(R.row(0)),
               gR.row(1).dot(R.row(0)) - gR.row(0).dot(R.row(1)));
  g_s[0] += e1.dot(a);
  g_s[1] += e2.dot(a);
  g_s[2] += a[2];
}

}  // namespace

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

double EulerZyxMap::angular_speed_bound(const Vec3& /*s*/, const Vec3& ds) const {
  return ds.lpNorm<1>();
}

// omega is the sum of the three rates along unit axes, whatever the angles.
double EulerZyxMap::angular_speed_bound_over(const Vec3& /*s_centre*/, double /*s_radius*/,
                                             const Vec3& rate_max) const {
  return rate_max.lpNorm<1>();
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

namespace {

// The passes behind the interface (attitude/map_passes.hpp).
struct Passes {
  using Second = Forward;
  static void forward2(const SigmaJet& j, Forward& fw, AttitudeState& out) {
    forward_into(j.s, j.ds, j.dds, fw, out);
  }
  static void backward2(const Forward& fw, const SigmaJet& j, const AttitudeAdjoint& g,
                        SigmaJet& out) {
    backward_from(fw, j.ds, j.dds, g.R, g.omega, g.omega_dot, out.s, out.ds, out.dds);
  }
  static void forward3(const SigmaJet& j, AttitudeState& out) {
    Forward3 fw;
    forward3_into(j.s, j.ds, j.dds, j.ddds, fw);
    jet3::to_state(fw.q, out, out.omega_ddot);
  }
  static void backward3(const SigmaJet& j, const AttitudeAdjoint& a, SigmaJet& out) {
    Forward3 fw;
    forward3_into(j.s, j.ds, j.dds, j.ddds, fw);
    jet3::Quat gq, gzy, ge[3];
    jet3::to_state_backward(fw.q, a.R, a.omega, a.omega_dot, a.omega_ddot, gq);
    jet3::qmul_backward(fw.zy, fw.e[0], gq, gzy, ge[0]);
    jet3::qmul_backward(fw.e[2], fw.e[1], gzy, ge[2], ge[1]);
    for (int axis = 0; axis < 3; ++axis) {
      const jet3::Quat& g = ge[axis];
      jet3::Scalar gh;
      jet3::compose_backward(fw.cos_h[axis], fw.h[axis], {g.v[0], g.d[0], g.dd[0], g.ddd[0]}, gh);
      jet3::compose_backward(fw.sin_h[axis], fw.h[axis],
                             {g.v[axis + 1], g.d[axis + 1], g.dd[axis + 1], g.ddd[axis + 1]}, gh);
      out.s[axis] += 0.5 * gh.v;
      out.ds[axis] += 0.5 * gh.d;
      out.dds[axis] += 0.5 * gh.dd;
      out.ddds[axis] += 0.5 * gh.ddd;
    }
  }
};

}  // namespace

void EulerZyxMap::forward(const SigmaJet& jet, AttitudeOrder order, AttitudeState& out,
                          AttitudeCache* cache) const {
  forward_passes<Passes>(jet, order, out, cache);
}

void EulerZyxMap::backward(const SigmaJet& jet, AttitudeOrder order,
                           const AttitudeAdjoint& adjoint, const AttitudeCache* cache,
                           SigmaJet& out) const {
  backward_passes<Passes>(jet, order, adjoint, cache, out);
}

}  // namespace omnitraj
