// The third order of every built-in attitude map (forward and backward at
// AttitudeOrder::third, for terms that read the angular jerk): it agrees with the second-order
// pass, omega'' is the time derivative of omega_dot along a curve, and the third-order
// backward is the transpose of the full Jacobian of the third-order forward, all against
// finite differences. Also the exponential map's fourth derivatives, and a map without the
// third order saying so.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "attitude_calls.hpp"
#include "attitude/attitude_map.hpp"
#include "attitude/lie_algebra.hpp"
#include "attitude/quaternion_jet3.hpp"

#include "support/builtin_maps.hpp"

namespace omnitraj {
namespace {

using testing::builtin;
using testing::central_difference;
using testing::map_names;
using testing::random_vec;

// Zero and tiny (the exponential map's series), both sides of its switch to the closed form
// (|phi| = 3), near gimbal lock, a 2 pi shell, far out (the stereographic pole), and random.
std::vector<Vec3> test_points() {
  std::mt19937 rng(17);
  const auto dir = [&] { return random_vec(rng).normalized(); };
  std::vector<Vec3> pts = {Vec3::Zero(),       1e-6 * dir(),
                           (3.0 - 1e-6) * dir(), (3.0 + 1e-6) * dir(),
                           Vec3(0.3, 1.4, -0.7), 6.2831853 * dir(),
                           30.0 * dir()};
  for (int i = 0; i < 6; ++i) pts.push_back(random_vec(rng));
  return pts;
}

using In = Eigen::Matrix<double, 12, 1>;   // sigma, sigma', sigma'', sigma'''
using Out = Eigen::Matrix<double, 18, 1>;  // R (column-major), omega, omega_dot, omega_ddot

Out forward_stacked(const AttitudeMap& map, const In& x) {
  AttitudeState st;
  Vec3 wdd;
  forward3(map, x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), x.segment<3>(9), st, wdd);
  Out o;
  o << Eigen::Map<const Eigen::Matrix<double, 9, 1>>(st.R.data()), st.omega, st.omega_dot, wdd;
  return o;
}

class AttitudeJerkTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { map_ = builtin().create(GetParam()); }
  double sigma_step(const Vec3& s) const { return testing::sigma_step(GetParam(), s); }
  std::unique_ptr<AttitudeMap> map_;
};

TEST_P(AttitudeJerkTest, ProvidesItAndAgreesWithTheSecondOrderPass) {
  ASSERT_TRUE(map_->has_angular_jerk());
  std::mt19937 rng(1);
  for (const Vec3& s : test_points()) {
    const Vec3 ds = random_vec(rng), dds = random_vec(rng), ddds = random_vec(rng);
    AttitudeState a, b;
    Vec3 wdd;
    forward2(*map_, s, ds, dds, a);
    forward3(*map_, s, ds, dds, ddds, b, wdd);
    EXPECT_LT((a.q - b.q).norm(), 1e-15);
    EXPECT_LT((a.R - b.R).norm(), 1e-15);
    EXPECT_LT((a.omega - b.omega).norm(), 1e-14 * (1.0 + a.omega.norm()));
    EXPECT_LT((a.omega_dot - b.omega_dot).norm(), 1e-14 * (1.0 + a.omega_dot.norm()));
    EXPECT_TRUE(wdd.allFinite());
  }
}

// omega'' = d omega_dot / dt along a random quartic sigma(t) (so sigma''' changes too).
TEST_P(AttitudeJerkTest, AngularJerkIsTheDerivativeOfOmegaDotAlongACurve) {
  std::mt19937 rng(2);
  for (const Vec3& s0 : test_points()) {
    const Vec3 b = random_vec(rng), c = random_vec(rng, 0.5), d = random_vec(rng, 0.3),
               e = random_vec(rng, 0.2);
    auto state = [&](double u, Vec3* wdd) {
      const Vec3 s = s0 + b * u + c * u * u + d * u * u * u + e * u * u * u * u;
      const Vec3 ds = b + 2.0 * c * u + 3.0 * d * u * u + 4.0 * e * u * u * u;
      const Vec3 dds = 2.0 * c + 6.0 * d * u + 12.0 * e * u * u;
      const Vec3 ddds = 6.0 * d + 24.0 * e * u;
      AttitudeState st;
      Vec3 w;
      forward3(*map_, s, ds, dds, ddds, st, w);
      if (wdd) *wdd = w;
      return st;
    };
    Vec3 wdd;
    state(0.0, &wdd);
    const Vec3 fd =
        central_difference([&](double u) -> Vec3 { return state(u, nullptr).omega_dot; }, 1e-3);
    EXPECT_LT((fd - wdd).norm(), 1e-8 * std::max(1.0, wdd.norm()))
        << GetParam() << " at s = " << s0.transpose() << "\n  analytic " << wdd.transpose()
        << "\n  fd       " << fd.transpose();
  }
}

// The 18 x 12 Jacobian, one unit adjoint per output, against differences of the third-order
// forward.
TEST_P(AttitudeJerkTest, BackwardJerkIsTheTransposeOfTheJacobian) {
  std::mt19937 rng(3);
  for (const Vec3& s : test_points()) {
    In x;
    x << s, random_vec(rng), random_vec(rng), random_vec(rng);
    Eigen::Matrix<double, 18, 12> J_fd, J;
    for (int i = 0; i < 12; ++i)
      J_fd.col(i) = central_difference(
          [&](double e) -> Out {
            In y = x;
            y[i] += e;
            return forward_stacked(*map_, y);
          },
          i < 3 ? sigma_step(s) : 1e-3);
    for (int k = 0; k < 18; ++k) {
      Out onehot = Out::Zero();
      onehot[k] = 1.0;
      const Mat3 gR = Eigen::Map<const Mat3>(onehot.data());
      Vec3 g[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
      backward3(*map_, x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), x.segment<3>(9), gR,
                          onehot.segment<3>(9), onehot.segment<3>(12), onehot.segment<3>(15),
                          g[0], g[1], g[2], g[3]);
      J.row(k) << g[0].transpose(), g[1].transpose(), g[2].transpose(), g[3].transpose();
    }
    ASSERT_TRUE(J.allFinite()) << "s = " << s.transpose();
    // Per output row, relative, with a floor at 1e-3 of the largest row of its quantity.
    const int start[4] = {0, 9, 12, 15}, size[4] = {9, 3, 3, 3};
    for (int q = 0; q < 4; ++q) {
      double largest = 0.0;
      for (int k = start[q]; k < start[q] + size[q]; ++k)
        largest = std::max(largest, J.row(k).norm());
      for (int k = start[q]; k < start[q] + size[q]; ++k) {
        const double scale = std::max({J.row(k).norm(), 1e-3 * largest, 1e-12});
        EXPECT_LT((J.row(k) - J_fd.row(k)).norm() / scale, 1e-6)
            << GetParam() << " output " << k << " at s = " << s.transpose() << "\n  analytic "
            << J.row(k) << "\n  fd       " << J_fd.row(k);
      }
    }
  }
}

// The third-order backward ADDS, and without an adjoint on omega'' it is the second-order
// one (sigma''' untouched).
TEST_P(AttitudeJerkTest, BackwardJerkAccumulatesAndReducesToBackward) {
  std::mt19937 rng(4);
  for (const Vec3& s : test_points()) {
    const Vec3 ds = random_vec(rng), dds = random_vec(rng), ddds = random_vec(rng);
    Mat3 gR;
    gR << random_vec(rng), random_vec(rng), random_vec(rng);
    const Vec3 gw = random_vec(rng), gdw = random_vec(rng);
    const Vec3 pre[4] = {random_vec(rng), random_vec(rng), random_vec(rng), random_vec(rng)};
    Vec3 a[3] = {pre[0], pre[1], pre[2]};
    Vec3 b[4] = {pre[0], pre[1], pre[2], pre[3]};
    backward2(*map_, s, ds, dds, gR, gw, gdw, a[0], a[1], a[2]);
    backward3(*map_, s, ds, dds, ddds, gR, gw, gdw, Vec3::Zero(), b[0], b[1], b[2], b[3]);
    for (int k = 0; k < 3; ++k)
      EXPECT_LT((a[k] - b[k]).norm(), 1e-12 * (1.0 + (a[k] - pre[k]).norm()))
          << GetParam() << " input " << k << " at s = " << s.transpose();
    EXPECT_EQ(b[3], pre[3]);
  }
}

INSTANTIATE_TEST_SUITE_P(BuiltinMaps, AttitudeJerkTest, ::testing::ValuesIn(map_names()),
                         [](const auto& info) { return info.param; });

// The fourth derivatives of the exponential map's scalars, against differences of the third,
// on both sides of the series switch (n = 9); the first four equal scalars()'s.
TEST(LieAlgebraJerk, FourthDerivativesOfTheScalars) {
  for (const double n : {1e-3, 0.5, 4.0, 8.9999, 9.0, 9.0001, 20.0, 150.0}) {
    jet3::Taylor4 c, s;
    LieAlgebraMap::scalars4(n, c, s);
    jet::Taylor3 c3, s3;
    LieAlgebraMap::scalars(n, c3, s3);
    EXPECT_EQ(c.f3, c3.f3);
    EXPECT_EQ(s.f3, s3.f3);
    EXPECT_EQ(s.f0, s3.f0);
    // Both third derivatives at once.
    const Eigen::Vector2d d3 = central_difference(
        [&](double e) -> Eigen::Vector2d {
          jet::Taylor3 a, b;
          LieAlgebraMap::scalars(n + e, a, b);
          return {a.f3, b.f3};
        },
        1e-4);
    EXPECT_NEAR(c.f4, d3[0], 1e-9 * std::max(1e-3, std::abs(c.f4))) << "n = " << n;
    EXPECT_NEAR(s.f4, d3[1], 1e-9 * std::max(1e-3, std::abs(s.f4))) << "n = " << n;
  }
  // At n = 0 from the series: s'''' = 4! / (2 * 4^4 * 9!) (the x^4 term of sin(u)/u is u^8/9!).
  jet3::Taylor4 c, s;
  LieAlgebraMap::scalars4(0.0, c, s);
  EXPECT_NEAR(s.f4, 24.0 / (2.0 * 256.0 * 362880.0), 1e-20);
}

// A map says how far it goes; one without the third order says so (the planner then refuses
// a term that reads the angular jerk, by name: tests/angular_jerk_chain_test.cpp).
class SecondOrderOnly final : public AttitudeMap {
 public:
  std::string name() const override { return "second_order_only"; }
  std::string description() const override { return "a test map"; }
  void forward(const SigmaJet&, AttitudeOrder, AttitudeState& out, AttitudeCache*) const override {
    out.q = Vec4(1, 0, 0, 0);
    out.R.setIdentity();
    out.omega.setZero();
    out.omega_dot.setZero();
  }
  void backward(const SigmaJet&, AttitudeOrder, const AttitudeAdjoint&, const AttitudeCache*,
                SigmaJet&) const override {}
  Vec3 from_quaternion(const Vec4&, const Vec3&) const override { return Vec3::Zero(); }
};

TEST(AttitudeJerk, AMapSaysHowFarItGoes) {
  EXPECT_FALSE(SecondOrderOnly().has_angular_jerk());
  EXPECT_EQ(SecondOrderOnly().highest_order(), AttitudeOrder::second);
  for (const char* name : {"stereographic", "euler_zyx", "lie_algebra"}) {
    EXPECT_TRUE(attitude_maps().create(name)->has_angular_jerk()) << name;
    EXPECT_EQ(attitude_maps().create(name)->highest_order(), AttitudeOrder::third) << name;
  }
}

}  // namespace
}  // namespace omnitraj
