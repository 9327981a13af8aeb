#include "attitude/stereographic.hpp"

#include <algorithm>
#include <stdexcept>

#include "attitude/map_passes.hpp"
#include "attitude/quaternion_jet.hpp"
#include "attitude/quaternion_jet3.hpp"

namespace omnitraj {

std::string StereographicMap::description() const {
  return "stereographic projection of the quaternion sphere from (1,0,0,0) (the paper's); "
         "no finite singularity, two preimages per attitude";
}

namespace {

// The second order in closed form. With a = 1 / (1 + n), n = s.s, m = s.s', p = s'.s' + s.s'',
//   omega     = 4 a^2 W,                    W = -2 m s + (n - 1) s'  + 2 s x s',
//   omega_dot = -16 a^3 m W + 4 a^2 V,      V = -2 p s + (n - 1) s'' + 2 s x s''
// (omega = 2 vec(q' (x) q*) for q = [1 - 2a, 2a s], and V = W').
// The quaternion jets through jet::to_state give the same numbers at about twice the work.
struct Forward {
  Vec4 q;
  Vec3 W, V;
  double a, m, p;
};

void forward_into(const Vec3& s, const Vec3& ds, const Vec3& dds, Forward& fw,
                  AttitudeState& out) {
  const double n = s.squaredNorm(), a = 1.0 / (1.0 + n);
  const double m = s.dot(ds), p = ds.squaredNorm() + s.dot(dds);
  fw.a = a, fw.m = m, fw.p = p;
  fw.q << 1.0 - 2.0 * a, 2.0 * a * s;
  fw.W = -2.0 * m * s + (n - 1.0) * ds + 2.0 * s.cross(ds);
  fw.V = -2.0 * p * s + (n - 1.0) * dds + 2.0 * s.cross(dds);
  const double h = 4.0 * a * a;
  out.q = fw.q;
  out.R = jet::rotation(fw.q);
  out.omega = h * fw.W;
  out.omega_dot = (-4.0 * a * m) * out.omega + h * fw.V;
}

void backward_from(const Forward& fw, const Vec3& s, const Vec3& ds, const Vec3& dds,
                   const Mat3& gR, const Vec3& gw, const Vec3& gd, Vec3& g_s, Vec3& g_ds,
                   Vec3& g_dds) {
  const double a = fw.a, m = fw.m, p = fw.p, n = s.squaredNorm();
  const double h = 4.0 * a * a, a3 = a * a * a;
  // omega_dot = -16 a^3 m W + h V and omega = h W.
  const double vW = gd.dot(fw.W);
  const Vec3 gW = h * gw - 16.0 * a3 * m * gd, gV = h * gd;
  double ga = 8.0 * a * (gw.dot(fw.W) + gd.dot(fw.V)) - 48.0 * a * a * m * vW;
  double gm = -16.0 * a3 * vW, gn = 0.0;
  // W = -2 m s + (n - 1) s' + 2 s x s'.
  gm -= 2.0 * s.dot(gW);
  gn += ds.dot(gW);
  Vec3 gs = -2.0 * m * gW + 2.0 * ds.cross(gW);
  Vec3 gds = (n - 1.0) * gW + 2.0 * gW.cross(s);
  // V = -2 p s + (n - 1) s'' + 2 s x s''.
  const double gp = -2.0 * s.dot(gV);
  gn += dds.dot(gV);
  gs += -2.0 * p * gV + 2.0 * dds.cross(gV);
  Vec3 gdds = (n - 1.0) * gV + 2.0 * gV.cross(s);
  // p = s'.s' + s.s'' and m = s.s'.
  gds += 2.0 * gp * ds + gm * s;
  gs += gp * dds + gm * ds;
  gdds += gp * s;
  // R = R(q), q = [1 - 2a, 2a s].
  Vec4 gq = Vec4::Zero();
  jet::rotation_backward(fw.q, gR, gq);
  gs += 2.0 * a * gq.tail<3>();
  ga += 2.0 * (s.dot(gq.tail<3>()) - gq[0]);
  // a = 1 / (1 + n), n = s.s.
  gn -= a * a * ga;
  gs += 2.0 * gn * s;
  g_s += gs;
  g_ds += gds;
  g_dds += gdds;
}

}  // namespace

namespace {

// scalars() one derivative further: g'''' = 48 a^5.
void scalars4(const Vec3& s, jet3::Taylor4& f, jet3::Taylor4& g) {
  const double a = 1.0 / (1.0 + s.squaredNorm());
  const double a2 = a * a, a3 = a2 * a, a4 = a3 * a, a5 = a4 * a;
  g = {2.0 * a, -2.0 * a2, 4.0 * a3, -12.0 * a4, 48.0 * a5};
  f = {1.0 - g.f0, -g.f1, -g.f2, -g.f3, -g.f4};
}

}  // namespace

double StereographicMap::angular_speed_bound(const Vec3& s, const Vec3& ds) const {
  return 4.0 * ds.norm() / (1.0 + s.squaredNorm());
}

// |omega| = 4 |sigma'| / (1 + |sigma|^2) (the map is conformal: 2 |q'| with
// |q'| = 2 |sigma'| / (1 + |sigma|^2)), largest where |sigma| is least.
double StereographicMap::angular_speed_bound_over(const Vec3& s_centre, double s_radius,
                                                  const Vec3& rate_max) const {
  const double least = std::max(0.0, s_centre.norm() - s_radius);
  return 4.0 * rate_max.norm() / (1.0 + least * least);
}

Vec3 StereographicMap::from_quaternion(const Vec4& q_in, const Vec3& near) const {
  const double norm = q_in.norm();
  if (!(norm > 0.0)) throw std::invalid_argument("stereographic: zero or invalid quaternion");
  const Vec4 q = q_in / norm;
  const double w = q[0];
  const Vec3 r = q.tail<3>();
  const double rr = r.squaredNorm();

  // From q: sigma = r / (1 - w); from -q: sigma = -r / (1 + w). On the unit sphere
  // 1 -+ w = rr / (1 +- w), which avoids cancelling when w is near +-1. A candidate whose
  // denominator vanishes is the pole (at infinity) and does not exist.
  bool has_a = true, has_b = true;
  Vec3 a, b;
  if (w <= 0.0)
    a = r / (1.0 - w);
  else if (rr > 0.0)
    a = r * ((1.0 + w) / rr);
  else
    has_a = false;
  if (w >= 0.0)
    b = -r / (1.0 + w);
  else if (rr > 0.0)
    b = -r * ((1.0 - w) / rr);
  else
    has_b = false;

  if (!has_a) return b;
  if (!has_b) return a;
  return (a - near).squaredNorm() <= (b - near).squaredNorm() ? a : b;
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
    backward_from(fw, j.s, j.ds, j.dds, g.R, g.omega, g.omega_dot, out.s, out.ds, out.dds);
  }
  static void forward3(const SigmaJet& j, AttitudeState& out) {
    jet3::Taylor4 f, g;
    scalars4(j.s, f, g);
    jet3::radial_forward3(f, g, j, out);
  }
  static void backward3(const SigmaJet& j, const AttitudeAdjoint& a, SigmaJet& out) {
    jet3::Taylor4 f, g;
    scalars4(j.s, f, g);
    jet3::radial_backward3(f, g, j, a, out);
  }
};

}  // namespace

void StereographicMap::forward(const SigmaJet& jet, AttitudeOrder order, AttitudeState& out,
                               AttitudeCache* cache) const {
  forward_passes<Passes>(jet, order, out, cache);
}

void StereographicMap::backward(const SigmaJet& jet, AttitudeOrder order,
                                const AttitudeAdjoint& adjoint, const AttitudeCache* cache,
                                SigmaJet& out) const {
  backward_passes<Passes>(jet, order, adjoint, cache, out);
}

}  // namespace omnitraj
