#include "attitude/stereographic.hpp"

#include <stdexcept>

#include "attitude/quaternion_jet.hpp"
#include "attitude/quaternion_jet3.hpp"

namespace omnitraj {

namespace {

// q = [f(n), g(n) sigma] with a = 1 / (1 + n): f = 1 - 2a, g = 2a, and a^(k) = (-1)^k k! a^(k+1).
void scalars(const Vec3& s, jet::Taylor3& f, jet::Taylor3& g) {
  const double a = 1.0 / (1.0 + s.squaredNorm());
  const double a2 = a * a, a3 = a2 * a, a4 = a3 * a;
  g = {2.0 * a, -2.0 * a2, 4.0 * a3, -12.0 * a4};
  f = {1.0 - g.f0, -g.f1, -g.f2, -g.f3};
}

}  // namespace

std::string StereographicMap::description() const {
  return "stereographic projection of the quaternion sphere from (1,0,0,0) (the paper's); "
         "no finite singularity, two preimages per attitude";
}

namespace {

void forward_into(const Vec3& s, const Vec3& ds, const Vec3& dds, jet::RadialPass& fw) {
  scalars(s, fw.f, fw.g);
  fw.q = jet::radial(fw.f, fw.g, s, ds, dds);
}

}  // namespace

void StereographicMap::forward(const Vec3& s, const Vec3& ds, const Vec3& dds,
                               AttitudeState& out) const {
  jet::RadialPass fw;
  forward_into(s, ds, dds, fw);
  jet::to_state(fw.q, out);
}

void StereographicMap::backward(const Vec3& s, const Vec3& ds, const Vec3& dds, const Mat3& gR,
                                const Vec3& g_omega, const Vec3& g_omega_dot, Vec3& g_s,
                                Vec3& g_ds, Vec3& g_dds) const {
  jet::RadialPass fw;
  forward_into(s, ds, dds, fw);
  jet::radial_pass_backward(fw, s, ds, dds, gR, g_omega, g_omega_dot, g_s, g_ds, g_dds);
}

void StereographicMap::forward_cached(const Vec3& s, const Vec3& ds, const Vec3& dds,
                                      AttitudeState& out, AttitudeCache& cache) const {
  jet::RadialPass fw;
  forward_into(s, ds, dds, fw);
  jet::to_state(fw.q, out);
  cache.put(fw);
}

void StereographicMap::backward_cached(const AttitudeCache& cache, const Vec3& s,
                                       const Vec3& ds, const Vec3& dds, const Mat3& gR,
                                       const Vec3& g_omega, const Vec3& g_omega_dot, Vec3& g_s,
                                       Vec3& g_ds, Vec3& g_dds) const {
  jet::radial_pass_backward(cache.get<jet::RadialPass>(), s, ds, dds, gR, g_omega, g_omega_dot,
                            g_s, g_ds, g_dds);
}

namespace {

// scalars() one derivative further: g'''' = 48 a^5.
void scalars4(const Vec3& s, jet3::Taylor4& f, jet3::Taylor4& g) {
  const double a = 1.0 / (1.0 + s.squaredNorm());
  const double a2 = a * a, a3 = a2 * a, a4 = a3 * a, a5 = a4 * a;
  g = {2.0 * a, -2.0 * a2, 4.0 * a3, -12.0 * a4, 48.0 * a5};
  f = {1.0 - g.f0, -g.f1, -g.f2, -g.f3, -g.f4};
}

}  // namespace

void StereographicMap::forward_jerk(const Vec3& s, const Vec3& ds, const Vec3& dds,
                                    const Vec3& ddds, AttitudeState& out,
                                    Vec3& omega_ddot) const {
  jet3::Taylor4 f, g;
  scalars4(s, f, g);
  jet3::to_state(jet3::radial(f, g, s, ds, dds, ddds), out, omega_ddot);
}

void StereographicMap::backward_jerk(const Vec3& s, const Vec3& ds, const Vec3& dds,
                                     const Vec3& ddds, const Mat3& gR, const Vec3& g_omega,
                                     const Vec3& g_omega_dot, const Vec3& g_omega_ddot,
                                     Vec3& g_s, Vec3& g_ds, Vec3& g_dds, Vec3& g_ddds) const {
  jet3::Taylor4 f, g;
  scalars4(s, f, g);
  jet3::Quat gq;
  jet3::to_state_backward(jet3::radial(f, g, s, ds, dds, ddds), gR, g_omega, g_omega_dot,
                          g_omega_ddot, gq);
  jet3::radial_backward(f, g, s, ds, dds, ddds, gq, g_s, g_ds, g_dds, g_ddds);
}

double StereographicMap::angular_speed_bound(const Vec3& s, const Vec3& ds) const {
  return 4.0 * ds.norm() / (1.0 + s.squaredNorm());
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

}  // namespace omnitraj
