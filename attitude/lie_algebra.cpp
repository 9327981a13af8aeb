#include "attitude/lie_algebra.hpp"

#include <cmath>
#include <stdexcept>

#include "attitude/map_passes.hpp"
#include "attitude/quaternion_jet3.hpp"

namespace omnitraj {

namespace {

constexpr double kPi = 3.14159265358979323846;

// With x = n / 4 and u = sqrt(x) = theta / 2:
//   C(x) = cos(u),  S(x) = sin(u) / u,  c(n) = C(n / 4),  s(n) = S(n / 4) / 2,
// and C' = -S / 2 (so C's derivatives follow from S's).
// Below x = kSeriesEnd the Taylor series of S (alternating, terms (-x)^m / (2m+1)!) is used;
// above it, Rayleigh's formula S^(k)(x) = (-1/2)^k j_k(u) / u^k with the closed-form spherical
// Bessel functions j_0..j_4, whose cancellation at u >= 1.5 costs at most two digits in S'''.
constexpr double kSeriesEnd = 2.25;
constexpr int kTerms = 16;  // at x = 2.25 the first dropped term of S''' is below 1e-21

struct SeriesCoefficients {
  double s[kTerms];  // (-1)^m / (2m+1)!
  constexpr SeriesCoefficients() : s() {
    double fact = 1.0;  // (2m+1)!
    for (int m = 0; m < kTerms; ++m) {
      if (m > 0) fact *= (2.0 * m) * (2.0 * m + 1.0);
      s[m] = (m % 2 == 0 ? 1.0 : -1.0) / fact;
    }
  }
};
constexpr SeriesCoefficients kSeries;

// S and its first K = 3 or 4 derivatives at x, S[0 .. K] (the fourth only for the angular
// jerk: the second-order path, which every evaluation takes, does not pay for it).
template <int K>
void bessel_scalars(double x, double& C, double* S) {
  static_assert(K == 3 || K == 4, "S up to the third or fourth derivative");
  if (x < kSeriesEnd) {
    // Horner for the polynomial and its first K derivatives at once; p[k] holds the k-th
    // derivative divided by k!.
    double p[K + 1] = {kSeries.s[kTerms - 1]};
    for (int m = kTerms - 2; m >= 0; --m) {
      for (int k = K; k > 0; --k) p[k] = p[k] * x + p[k - 1];
      p[0] = p[0] * x + kSeries.s[m];
    }
    double factorial = 1.0;
    for (int k = 0; k <= K; ++k) {
      if (k > 1) factorial *= k;
      S[k] = factorial * p[k];
    }
    C = std::cos(std::sqrt(x));
    return;
  }
  const double u = std::sqrt(x), iu = 1.0 / u, iu2 = iu * iu;
  const double sn = std::sin(u), cs = std::cos(u);
  const double j0 = sn * iu;
  const double j1 = sn * iu2 - cs * iu;
  const double j2 = (3.0 * iu2 - 1.0) * sn * iu - 3.0 * cs * iu2;
  const double j3 = (15.0 * iu2 * iu - 6.0 * iu) * sn * iu - (15.0 * iu2 - 1.0) * cs * iu;
  S[0] = j0;
  S[1] = -0.5 * j1 * iu;
  S[2] = 0.25 * j2 * iu2;
  S[3] = -0.125 * j3 * iu2 * iu;
  if constexpr (K == 4) {
    // j_4 cancels more: about 3.5 digits at u = 1.5.
    const double j4 = (105.0 * iu2 * iu2 - 45.0 * iu2 + 1.0) * sn * iu -
                      (105.0 * iu2 - 10.0) * cs * iu2;
    S[4] = 0.0625 * j4 * iu2 * iu2;
  }
  C = cs;
}

}  // namespace

void LieAlgebraMap::scalars(double n, jet::Taylor3& c, jet::Taylor3& s) {
  double C, S[4];
  bessel_scalars<3>(0.25 * n, C, S);
  // d/dn = (1/4) d/dx.
  c = {C, -S[0] / 8.0, -S[1] / 32.0, -S[2] / 128.0};
  s = {S[0] / 2.0, S[1] / 8.0, S[2] / 32.0, S[3] / 128.0};
}

void LieAlgebraMap::scalars4(double n, jet3::Taylor4& c, jet3::Taylor4& s) {
  double C, S[5];
  bessel_scalars<4>(0.25 * n, C, S);
  c = {C, -S[0] / 8.0, -S[1] / 32.0, -S[2] / 128.0, -S[3] / 512.0};
  s = {S[0] / 2.0, S[1] / 8.0, S[2] / 32.0, S[3] / 128.0, S[4] / 512.0};
}

std::string LieAlgebraMap::description() const {
  return "exponential map of a rotation vector (axis * angle); exact at zero, "
         "preimages repeat every 2 pi along the axis";
}

namespace {

void forward_into(const Vec3& s, const Vec3& ds, const Vec3& dds, jet::RadialPass& fw) {
  LieAlgebraMap::scalars(s.squaredNorm(), fw.f, fw.g);
  fw.q = jet::radial(fw.f, fw.g, s, ds, dds);
}

}  // namespace

double LieAlgebraMap::angular_speed_bound(const Vec3& /*s*/, const Vec3& ds) const {
  return ds.norm();
}

// omega = J(sigma) sigma', and the singular values of J are 1 (along sigma) and
// |sin(theta/2) / (theta/2)| <= 1 (across it).
double LieAlgebraMap::angular_speed_bound_over(const Vec3& /*s_centre*/, double /*s_radius*/,
                                               const Vec3& rate_max) const {
  return rate_max.norm();
}

Vec3 LieAlgebraMap::from_quaternion(const Vec4& q_in, const Vec3& near) const {
  const double norm = q_in.norm();
  if (!(norm > 0.0)) throw std::invalid_argument("lie_algebra: zero or invalid quaternion");
  const Vec4 q = q_in / norm;
  const Vec3 r = q.tail<3>();
  const double rn = r.norm();
  const double two_pi = 2.0 * kPi;

  if (rn == 0.0) {
    // The identity: 0 and every sphere |phi| = 2 pi k. Take the nearest point of the nearest.
    const double nn = near.norm();
    const double k = std::round(nn / two_pi);
    if (k == 0.0 || nn == 0.0) return Vec3::Zero();
    return near * (k * two_pi / nn);
  }
  // Preimages are axis * t for t in theta + 2 pi Z (negative t covers the flipped axis);
  // take the t nearest the projection of `near` on the axis.
  const Vec3 axis = r / rn;
  const double theta = 2.0 * std::atan2(rn, q[0]);  // in (0, 2 pi)
  const double k = std::round((near.dot(axis) - theta) / two_pi);
  return axis * (theta + k * two_pi);
}

namespace {

// The passes behind the interface (attitude/map_passes.hpp).
struct Passes {
  using Second = jet::RadialPass;
  static void forward2(const SigmaJet& j, jet::RadialPass& fw, AttitudeState& out) {
    forward_into(j.s, j.ds, j.dds, fw);
    jet::to_state(fw.q, out);
  }
  static void backward2(const jet::RadialPass& fw, const SigmaJet& j, const AttitudeAdjoint& g,
                        SigmaJet& out) {
    jet::radial_pass_backward(fw, j.s, j.ds, j.dds, g.R, g.omega, g.omega_dot, out.s, out.ds,
                              out.dds);
  }
  static void forward3(const SigmaJet& j, AttitudeState& out) {
    jet3::Taylor4 f, g;
    LieAlgebraMap::scalars4(j.s.squaredNorm(), f, g);
    jet3::radial_forward3(f, g, j, out);
  }
  static void backward3(const SigmaJet& j, const AttitudeAdjoint& a, SigmaJet& out) {
    jet3::Taylor4 f, g;
    LieAlgebraMap::scalars4(j.s.squaredNorm(), f, g);
    jet3::radial_backward3(f, g, j, a, out);
  }
};

}  // namespace

void LieAlgebraMap::forward(const SigmaJet& jet, AttitudeOrder order, AttitudeState& out,
                            AttitudeCache* cache) const {
  forward_passes<Passes>(jet, order, out, cache);
}

void LieAlgebraMap::backward(const SigmaJet& jet, AttitudeOrder order,
                             const AttitudeAdjoint& adjoint, const AttitudeCache* cache,
                             SigmaJet& out) const {
  backward_passes<Passes>(jet, order, adjoint, cache, out);
}

}  // namespace omnitraj
