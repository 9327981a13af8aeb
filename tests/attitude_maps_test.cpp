// Every registered attitude map against finite differences of itself and against independent
// formulas: R, q, omega, omega_dot along a curve; the full Jacobian of backward; from_quaternion's
// round trip and branch choice; the registry.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "attitude_calls.hpp"
#include "attitude/attitude_map.hpp"
#include "attitude/lie_algebra.hpp"
#include "attitude/quaternion_jet.hpp"

#include "support/builtin_maps.hpp"

// forward and backward run per sample in the planner's hot loop and must not touch the heap.
// Every allocation (operator new and Eigen's alike) ends in malloc; on glibc this program's
// malloc replaces the library's and forwards to its internal entry point. Not under sanitizers,
// which own malloc.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ATT_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || \
    __has_feature(thread_sanitizer)
#define ATT_TEST_SANITIZED 1
#endif
#endif
#if defined(__GLIBC__) && !defined(ATT_TEST_SANITIZED)
#define ATT_TEST_COUNTS_MALLOC 1
#include <atomic>
static std::atomic<long> g_mallocs{0};
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* malloc(std::size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace omnitraj {
namespace {

constexpr double kPi = 3.14159265358979323846;

using testing::builtin;
using testing::central_difference;
using testing::map_names;
using testing::random_vec;

Vec3 random_dir(std::mt19937& rng) { return random_vec(rng).normalized(); }

// Points that stress each map: zero, tiny and small (series of the exponential map), both sides
// of the exponential map's switch from series to closed form (|phi| = 3), gimbal lock of the
// Euler angles, 2 pi shells, and large values (near the stereographic pole).
std::vector<Vec3> test_points() {
  std::mt19937 rng(7);
  std::vector<Vec3> pts = {Vec3::Zero(),
                           1e-9 * random_dir(rng),
                           1e-4 * random_dir(rng),
                           (3.0 - 1e-6) * random_dir(rng),
                           (3.0 + 1e-6) * random_dir(rng),
                           Vec3(0.3, kPi / 2, -0.7),
                           Vec3(-1.1, -kPi / 2 + 1e-7, 0.4),
                           2.0 * kPi * random_dir(rng),
                           30.0 * random_dir(rng),
                           300.0 * random_dir(rng)};
  for (int i = 0; i < 6; ++i) pts.push_back(random_vec(rng));
  return pts;
}

// The 15 outputs of forward stacked: R (column-major), omega, omega_dot.
using Out = Eigen::Matrix<double, 15, 1>;
using In = Eigen::Matrix<double, 9, 1>;

Out stack(const AttitudeState& st) {
  Out o;
  o.head<9>() = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(st.R.data());
  o.segment<3>(9) = st.omega;
  o.tail<3>() = st.omega_dot;
  return o;
}

Out forward_stacked(const AttitudeMap& map, const In& x) {
  AttitudeState st;
  forward2(map, x.head<3>(), x.segment<3>(3), x.tail<3>(), st);
  return stack(st);
}

Mat3 reference_rotation(const Vec4& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
}

// q1 == +-q2.
double quaternion_distance(const Vec4& q1, const Vec4& q2) {
  return std::min((q1 - q2).norm(), (q1 + q2).norm());
}

Vec4 quaternion_of(const AttitudeMap& map, const Vec3& s) {
  AttitudeState st;
  forward2(map, s, Vec3::Zero(), Vec3::Zero(), st);
  return st.q;
}

class AttitudeMapTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { map_ = builtin().create(GetParam()); }

  double sigma_step(const Vec3& s) const { return testing::sigma_step(GetParam(), s); }

  std::unique_ptr<AttitudeMap> map_;
};

TEST_P(AttitudeMapTest, NameAndDescription) {
  EXPECT_EQ(map_->name(), GetParam());
  EXPECT_FALSE(map_->description().empty());
}

TEST_P(AttitudeMapTest, RotationIsOrthonormalAndMatchesQuaternion) {
  std::mt19937 rng(1);
  for (const Vec3& s : test_points()) {
    AttitudeState st;
    forward2(*map_, s, random_vec(rng), random_vec(rng), st);
    EXPECT_NEAR(st.q.norm(), 1.0, 1e-14) << "s = " << s.transpose();
    EXPECT_LT((st.R * st.R.transpose() - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(st.R.determinant(), 1.0, 1e-14);
    EXPECT_LT((st.R - reference_rotation(st.q)).norm(), 1e-14) << "s = " << s.transpose();
  }
}

// omega^ = dR/dt R^T (world frame) and omega_dot = d omega / dt along a random cubic sigma(t).
TEST_P(AttitudeMapTest, OmegaAndOmegaDotMatchFiniteDifferencesAlongCurve) {
  std::mt19937 rng(2);
  for (const Vec3& s0 : test_points()) {
    const Vec3 b = random_vec(rng), c = random_vec(rng, 0.5), d = random_vec(rng, 0.3);
    const double t0 = 0.2;
    // Shifted so that sigma(t0) = s0.
    auto sigma = [&](double t, Vec3& s, Vec3& ds, Vec3& dds) {
      const double u = t - t0;
      s = s0 + b * u + c * u * u + d * u * u * u;
      ds = b + 2.0 * c * u + 3.0 * d * u * u;
      dds = 2.0 * c + 6.0 * d * u;
    };
    auto state = [&](double t) {
      Vec3 s, ds, dds;
      sigma(t, s, ds, dds);
      AttitudeState st;
      forward2(*map_, s, ds, dds, st);
      return st;
    };
    const double h = 1e-3;
    const AttitudeState st = state(t0);
    const Mat3 dR = central_difference([&](double e) -> Mat3 { return state(t0 + e).R; }, h);
    const Vec3 omega_fd = vee(dR * st.R.transpose());
    const Vec3 omega_dot_fd =
        central_difference([&](double e) -> Vec3 { return state(t0 + e).omega; }, h);
    const Vec4 dq = central_difference([&](double e) -> Vec4 { return state(t0 + e).q; }, h);

    EXPECT_LT((omega_fd - st.omega).norm(), 1e-8 * std::max(1.0, st.omega.norm()))
        << "s = " << s0.transpose() << " omega " << st.omega.transpose() << " fd "
        << omega_fd.transpose();
    EXPECT_LT((omega_dot_fd - st.omega_dot).norm(), 1e-8 * std::max(1.0, st.omega_dot.norm()))
        << "s = " << s0.transpose() << " omega_dot " << st.omega_dot.transpose() << " fd "
        << omega_dot_fd.transpose();
    // The skew part of dR/dt R^T is all of it: R stays orthonormal along the curve.
    EXPECT_LT((dR * st.R.transpose() + st.R * dR.transpose()).norm(), 1e-8);
    // q stays unit along the curve: q . q' = 0.
    EXPECT_LT(std::abs(st.q.dot(dq)), 1e-8);
  }
}

// The full 15 x 9 Jacobian from backward (one unit adjoint per output) against central
// differences of forward, output by output.
TEST_P(AttitudeMapTest, BackwardMatchesFiniteDifferencesOfForward) {
  std::mt19937 rng(3);
  double worst = 0.0;
  for (const Vec3& s : test_points()) {
    In x;
    x << s, random_vec(rng), random_vec(rng);

    Eigen::Matrix<double, 15, 9> J_fd;
    for (int i = 0; i < 9; ++i) {
      J_fd.col(i) = central_difference(
          [&](double e) -> Out {
            In y = x;
            y[i] += e;
            return forward_stacked(*map_, y);
          },
          i < 3 ? sigma_step(s) : 1e-3);
    }

    Eigen::Matrix<double, 15, 9> J;
    for (int k = 0; k < 15; ++k) {
      Out onehot = Out::Zero();
      onehot[k] = 1.0;
      const Mat3 gR = Eigen::Map<const Mat3>(onehot.data());
      Vec3 g_s = Vec3::Zero(), g_ds = Vec3::Zero(), g_dds = Vec3::Zero();
      backward2(*map_, x.head<3>(), x.segment<3>(3), x.tail<3>(), gR, onehot.segment<3>(9),
                     onehot.tail<3>(), g_s, g_ds, g_dds);
      J.row(k) << g_s.transpose(), g_ds.transpose(), g_dds.transpose();
    }
    ASSERT_TRUE(J.allFinite()) << "s = " << s.transpose();

    // Relative error per output row, with a floor at 1e-3 of the largest row of the same
    // quantity (R, omega or omega_dot) so that rows that are zero by structure still count.
    const int group_start[3] = {0, 9, 12}, group_size[3] = {9, 3, 3};
    for (int g = 0; g < 3; ++g) {
      double largest = 0.0;
      for (int k = group_start[g]; k < group_start[g] + group_size[g]; ++k)
        largest = std::max(largest, J.row(k).norm());
      for (int k = group_start[g]; k < group_start[g] + group_size[g]; ++k) {
        const double scale = std::max({J.row(k).norm(), 1e-3 * largest, 1e-12});
        const double err = (J.row(k) - J_fd.row(k)).norm() / scale;
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-6) << "output " << k << " at s = " << s.transpose() << "\n  analytic "
                             << J.row(k) << "\n  fd       " << J_fd.row(k);
      }
    }
  }
  std::printf("[ %s ] worst relative Jacobian error %.2e\n", GetParam().c_str(), worst);
}

// A random adjoint at once, and backward ADDS to what is already in the outputs.
TEST_P(AttitudeMapTest, BackwardIsAVectorJacobianProductAndAccumulates) {
  std::mt19937 rng(4);
  for (const Vec3& s : test_points()) {
    const Vec3 ds = random_vec(rng), dds = random_vec(rng);
    Mat3 gR;
    gR << random_vec(rng), random_vec(rng), random_vec(rng);
    const Vec3 g_omega = random_vec(rng), g_omega_dot = random_vec(rng);
    auto loss = [&](const In& x) {
      AttitudeState st;
      forward2(*map_, x.head<3>(), x.segment<3>(3), x.tail<3>(), st);
      return (gR.array() * st.R.array()).sum() + g_omega.dot(st.omega) +
             g_omega_dot.dot(st.omega_dot);
    };
    In x;
    x << s, ds, dds;
    In grad_fd;
    for (int i = 0; i < 9; ++i) {
      grad_fd[i] = central_difference(
          [&](double e) {
            In y = x;
            y[i] += e;
            return loss(y);
          },
          i < 3 ? sigma_step(s) : 1e-3);
    }
    const Vec3 pre_s = random_vec(rng), pre_ds = random_vec(rng), pre_dds = random_vec(rng);
    Vec3 g_s = pre_s, g_ds = pre_ds, g_dds = pre_dds;
    backward2(*map_, s, ds, dds, gR, g_omega, g_omega_dot, g_s, g_ds, g_dds);
    In grad;
    grad << g_s - pre_s, g_ds - pre_ds, g_dds - pre_dds;
    EXPECT_LT((grad - grad_fd).norm(), 1e-7 * std::max(1.0, grad.norm()))
        << "s = " << s.transpose() << "\n  analytic " << grad.transpose() << "\n  fd       "
        << grad_fd.transpose();
  }
}

// from_quaternion(q(s), near = s) is s itself (s is a preimage at distance zero), and for any
// `near` it returns a preimage of the same attitude.
TEST_P(AttitudeMapTest, FromQuaternionRoundTrip) {
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) {
    const Vec3 s = random_vec(rng, 1.5);
    const Vec4 q = quaternion_of(*map_, s);
    const Vec3 back = map_->from_quaternion(q, s);
    EXPECT_LT((back - s).norm(), 1e-9 * std::max(1.0, s.norm())) << s.transpose();
    const Vec3 near = random_vec(rng, 5.0);
    const Vec3 other = map_->from_quaternion(q, near);
    EXPECT_LT(quaternion_distance(quaternion_of(*map_, other), q), 1e-12);
    // Either sign of q names the same attitude.
    EXPECT_LT((map_->from_quaternion(-q, near) - other).norm(), 1e-9 * (1.0 + other.norm()));
  }
  // The identity, and a non-unit input (it is normalised).
  for (const Vec4& q : {Vec4(1, 0, 0, 0), Vec4(-1, 0, 0, 0)}) {
    const Vec3 s = map_->from_quaternion(q, Vec3::Zero());
    EXPECT_LT(s.norm(), 1e-15);
  }
  const Vec3 s(0.3, -0.2, 0.5);
  EXPECT_LT((map_->from_quaternion(3.0 * quaternion_of(*map_, s), s) - s).norm(), 1e-12);
}

TEST_P(AttitudeMapTest, SingularityMarginIsConsistent) {
  const Vec3 s(0.1, 0.2, 0.3);
  const double m = map_->singularity_margin(s);
  if (std::isinf(m)) {
    EXPECT_EQ(map_->singularity_threshold(), 0.0);
  } else {
    EXPECT_GT(map_->singularity_threshold(), 0.0);
    EXPECT_FALSE(map_->singularity_note().empty());
  }
}

TEST_P(AttitudeMapTest, ForwardAndBackwardDoNotAllocate) {
#ifndef ATT_TEST_COUNTS_MALLOC
  GTEST_SKIP() << "malloc is not counted in this build";
#else
  std::mt19937 rng(6);
  const std::vector<Vec3> pts = test_points();
  const Vec3 ds = random_vec(rng), dds = random_vec(rng);
  const Mat3 gR = Mat3::Constant(0.3);
  Vec3 g_s = Vec3::Zero(), g_ds = Vec3::Zero(), g_dds = Vec3::Zero();
  AttitudeState st;
  const long before = g_mallocs.load();
  for (const Vec3& s : pts) {
    forward2(*map_, s, ds, dds, st);
    backward2(*map_, s, ds, dds, gR, ds, dds, g_s, g_ds, g_dds);
  }
  const long after = g_mallocs.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(g_s.allFinite() && st.R.allFinite());
  // The counter itself works.
  auto* probe = new std::vector<double>(100);
  asm volatile("" : : "g"(probe) : "memory");  // keep the allocation from being elided
  EXPECT_GT(g_mallocs.load(), after);
  delete probe;
#endif
}

// The cached pair computes what the stateless pair does (the same arithmetic; only a compiler
// contracting differently per call site, e.g. with FMA, may change the last bits): the core
// uses the cached one in the objective and the constrained form, the dense check the other.
TEST_P(AttitudeMapTest, CachedForwardAndBackwardEqualTheStatelessOnes) {
  std::mt19937 rng(11);
  AttitudeCache cache;
  auto close = [](const auto& x, const auto& y) {
    return (x - y).norm() <= 1e-14 * (1.0 + x.norm());
  };
  for (const Vec3& s : test_points()) {
    const Vec3 ds = random_vec(rng), dds = random_vec(rng);
    const Mat3 gR = Mat3::Random();
    const Vec3 gw = random_vec(rng), gdw = random_vec(rng);
    AttitudeState a, b;
    forward2(*map_, s, ds, dds, a);
    forward2(*map_, s, ds, dds, b, &cache);
    EXPECT_TRUE(close(stack(a), stack(b))) << "s = " << s.transpose();
    EXPECT_TRUE(close(a.q, b.q));
    Vec3 g1 = Vec3::Ones(), g2 = Vec3::Ones(), g3 = Vec3::Ones();
    Vec3 h1 = Vec3::Ones(), h2 = Vec3::Ones(), h3 = Vec3::Ones();
    backward2(*map_, s, ds, dds, gR, gw, gdw, g1, g2, g3);
    backward2(*map_, s, ds, dds, gR, gw, gdw, h1, h2, h3, &cache);
    EXPECT_TRUE(close(g1, h1)) << "s = " << s.transpose() << ": " << g1.transpose() << " vs "
                               << h1.transpose();
    EXPECT_TRUE(close(g2, h2));
    EXPECT_TRUE(close(g3, h3));
  }
}

// angular_speed_bound is an upper bound on |omega| (the culling in the objective relies on it)
// and, for the stereographic map, where the map is conformal, equal to it.
TEST_P(AttitudeMapTest, AngularSpeedBoundHolds) {
  std::mt19937 rng(5);
  double tightest = 0.0;
  for (const Vec3& s : test_points())
    for (int r = 0; r < 20; ++r) {
      const Vec3 ds = random_vec(rng, r % 2 ? 0.1 : 3.0);
      AttitudeState a;
      forward2(*map_, s, ds, Vec3::Zero(), a);
      const double bound = map_->angular_speed_bound(s, ds), w = a.omega.norm();
      ASSERT_TRUE(std::isfinite(bound));
      EXPECT_LE(w, bound * (1.0 + 1e-12)) << "s = " << s.transpose() << ", ds = " << ds.transpose();
      if (GetParam() == "stereographic")
        EXPECT_NEAR(w, bound, 1e-12 * std::max(1.0, bound));
      tightest = std::max(tightest, w / bound);
    }
  EXPECT_GT(tightest, 0.5);  // a bound, not a huge overestimate
}

INSTANTIATE_TEST_SUITE_P(AllMaps, AttitudeMapTest, ::testing::ValuesIn(map_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

// ---------------------------------------------------------------- map-specific behaviour

TEST(Stereographic, FormulaAndShadowPoint) {
  auto map = builtin().create("stereographic");
  const Vec3 s(0.4, -0.3, 1.2);
  const double n = s.squaredNorm();
  Vec4 expected;
  expected << (n - 1) / (n + 1), 2.0 * s / (n + 1);
  EXPECT_LT((quaternion_of(*map, s) - expected).norm(), 1e-15);

  // The other preimage is -s / |s|^2 (from -q).
  const Vec3 shadow = -s / n;
  EXPECT_LT((quaternion_of(*map, shadow) + expected).norm(), 1e-15);
  EXPECT_LT((map->from_quaternion(expected, 1.01 * shadow) - shadow).norm(), 1e-14);
  EXPECT_LT((map->from_quaternion(expected, 0.99 * s) - s).norm(), 1e-14);
  EXPECT_LT((map->from_quaternion(-expected, 1.01 * shadow) - shadow).norm(), 1e-14);
}

TEST(Stereographic, NearThePole) {
  auto map = builtin().create("stereographic");
  // A rotation by 2e-8 rad: one preimage is tiny, the other huge (~1e8), both exact.
  const double eps = 1e-8;
  const Vec3 axis = Vec3(1, 2, -2).normalized();
  Vec4 q;
  q << std::cos(eps / 2), std::sin(eps / 2) * axis;
  const Vec3 small = map->from_quaternion(q, Vec3::Zero());
  const Vec3 large = map->from_quaternion(q, 1e9 * axis);
  EXPECT_LT(small.norm(), 1e-8);
  EXPECT_GT(large.norm(), 1e7);
  EXPECT_LT(quaternion_distance(quaternion_of(*map, small), q), 1e-15);
  EXPECT_LT(quaternion_distance(quaternion_of(*map, large), q), 1e-15);
  EXPECT_LT((small.dot(large) + 1.0), 1e-9);  // shadow points: s_large = -s_small / |s_small|^2
}

TEST(EulerZyx, MatchesElementaryRotations) {
  auto map = builtin().create("euler_zyx");
  const double r = 0.3, p = -0.8, y = 2.1;
  const Mat3 R = (Eigen::AngleAxisd(y, Vec3::UnitZ()) * Eigen::AngleAxisd(p, Vec3::UnitY()) *
                  Eigen::AngleAxisd(r, Vec3::UnitX()))
                     .toRotationMatrix();
  AttitudeState st;
  forward2(*map, Vec3(r, p, y), Vec3::Zero(), Vec3::Zero(), st);
  EXPECT_LT((st.R - R).norm(), 1e-15);
}

TEST(EulerZyx, BranchesAndWraps) {
  auto map = builtin().create("euler_zyx");
  const Vec3 s(0.2, 0.4, 0.1);
  const Vec4 q = quaternion_of(*map, s);
  // Yaw near 2 pi + 0.1 returns 2 pi + 0.1, not 0.1.
  const Vec3 wrapped(0.2, 0.4, 2 * kPi + 0.1);
  EXPECT_LT((map->from_quaternion(q, wrapped + Vec3(0.05, -0.05, 0.3)) - wrapped).norm(), 1e-12);
  // The other pitch branch (r + pi, pi - p, y + pi), when it is the nearer one.
  const Vec3 flipped(0.2 + kPi, kPi - 0.4, 0.1 + kPi);
  EXPECT_LT(quaternion_distance(quaternion_of(*map, flipped), q), 1e-15);
  EXPECT_LT((map->from_quaternion(q, flipped + Vec3(0.1, 0.2, -0.1)) - flipped).norm(), 1e-12);
  const Vec3 flipped_back = flipped - Vec3(2 * kPi, 0, 0);
  EXPECT_LT((map->from_quaternion(q, flipped_back) - flipped_back).norm(), 1e-12);
}

TEST(EulerZyx, GimbalLockKeepsRoll) {
  auto map = builtin().create("euler_zyx");
  for (const double pitch : {kPi / 2, -kPi / 2}) {
    const Vec4 q = quaternion_of(*map, Vec3(0.3, pitch, 1.0));
    for (const Vec3& near : {Vec3(1.2, pitch - 0.1, 1.9), Vec3(-2.0, pitch + 2 * kPi, 0.0)}) {
      const Vec3 s = map->from_quaternion(q, near);
      EXPECT_EQ(s[0], near[0]);
      EXPECT_NEAR(s[1], std::round((near[1] - pitch) / (2 * kPi)) * 2 * kPi + pitch, 1e-7);
      EXPECT_LT(quaternion_distance(quaternion_of(*map, s), q), 1e-12) << s.transpose();
      EXPECT_LT(std::abs(s[2] - near[2]), kPi + 1e-12);
    }
  }
}

TEST(EulerZyx, SingularityMargin) {
  auto map = builtin().create("euler_zyx");
  EXPECT_DOUBLE_EQ(map->singularity_margin(Vec3(0.5, 0.0, -1.0)), 1.0);
  EXPECT_NEAR(map->singularity_threshold(), std::cos(80.0 * kPi / 180.0), 1e-15);
  EXPECT_LT(map->singularity_margin(Vec3(0.0, 85.0 * kPi / 180.0, 0.0)),
            map->singularity_threshold());
  EXPECT_GT(map->singularity_margin(Vec3(0.0, -75.0 * kPi / 180.0, 0.0)),
            map->singularity_threshold());
  EXPECT_NE(map->singularity_note().find("gimbal"), std::string::npos);
}

TEST(LieAlgebra, ExactAtZero) {
  auto map = builtin().create("lie_algebra");
  const Vec3 ds(0.3, -0.7, 1.1), dds(-0.2, 0.5, 0.9);
  AttitudeState st;
  forward2(*map, Vec3::Zero(), ds, dds, st);
  EXPECT_EQ(st.q, Vec4(1, 0, 0, 0));
  EXPECT_EQ(st.R, Mat3::Identity());
  EXPECT_LT((st.omega - ds).norm(), 1e-16);
  EXPECT_LT((st.omega_dot - dds).norm(), 1e-16);
  // And q = [cos(theta/2), sin(theta/2) axis] elsewhere, tiny included.
  for (const double theta : {1e-9, 1e-4, 1.0, 2.999999, 3.000001, 7.0, 40.0}) {
    const Vec3 axis = Vec3(2, -1, 3).normalized();
    Vec4 expected;
    expected << std::cos(theta / 2), std::sin(theta / 2) * axis;
    forward2(*map, theta * axis, ds, dds, st);
    EXPECT_LT((st.q - expected).norm(), 1e-15) << theta;
  }
}

// The scalar functions of n and their derivatives, on both sides of the series switch (n = 9).
TEST(LieAlgebra, ScalarFunctionsAndDerivatives) {
  for (const double n : {0.0, 1e-18, 1e-8, 0.5, 4.0, 8.9999, 9.0, 9.0001, 20.0, 150.0}) {
    jet::Taylor3 c, s;
    LieAlgebraMap::scalars(n, c, s);
    const double th = std::sqrt(n);
    EXPECT_NEAR(c.f0, std::cos(th / 2), 1e-16);
    if (n > 1e-6) EXPECT_NEAR(s.f0, std::sin(th / 2) / th, 1e-16);
    // Each derivative against a central difference of the one below it.
    const double h = 1e-4;
    auto at = [](double m) {
      jet::Taylor3 a, b;
      LieAlgebraMap::scalars(m, a, b);
      return Eigen::Matrix<double, 8, 1>(a.f0, a.f1, a.f2, a.f3, b.f0, b.f1, b.f2, b.f3);
    };
    if (n >= 2 * h) {
      const Eigen::Matrix<double, 8, 1> d =
          central_difference([&](double e) { return at(n + e); }, h);
      const Eigen::Matrix<double, 8, 1> v = at(n);
      for (int f = 0; f < 2; ++f) {
        for (int k = 0; k < 3; ++k) {
          const double an = v[4 * f + k + 1], fd = d[4 * f + k];
          EXPECT_NEAR(an, fd, 1e-9 * std::max(1e-3, std::abs(an)))
              << "n = " << n << " function " << f << " derivative " << k + 1;
        }
      }
    }
  }
  // Values at n = 0 from the series: c = 1, c' = -1/8, s = 1/2, s' = -1/48.
  jet::Taylor3 c, s;
  LieAlgebraMap::scalars(0.0, c, s);
  EXPECT_DOUBLE_EQ(c.f1, -1.0 / 8);
  EXPECT_DOUBLE_EQ(s.f0, 0.5);
  EXPECT_DOUBLE_EQ(s.f1, -1.0 / 48);
  // The two evaluations agree across the switch.
  jet::Taylor3 c1, s1, c2, s2;
  LieAlgebraMap::scalars(9.0 * (1 - 1e-15), c1, s1);
  LieAlgebraMap::scalars(9.0, c2, s2);
  EXPECT_NEAR(s1.f3, s2.f3, 1e-15);
  EXPECT_NEAR(s1.f2, s2.f2, 1e-15);
}

TEST(LieAlgebra, BranchesOnTwoPiShells) {
  auto map = builtin().create("lie_algebra");
  const Vec3 axis = Vec3(1, 1, -0.5).normalized();
  const double theta = 1.0;
  const Vec4 q = quaternion_of(*map, theta * axis);
  const Vec3 outer = axis * (theta + 2 * kPi);
  EXPECT_LT((map->from_quaternion(q, outer + Vec3(0.3, -0.2, 0.1)) - outer).norm(), 1e-12);
  const Vec3 flipped = -axis * (2 * kPi - theta);
  EXPECT_LT((map->from_quaternion(q, flipped * 1.1) - flipped).norm(), 1e-12);
  EXPECT_LT((map->from_quaternion(-q, flipped * 1.1) - flipped).norm(), 1e-12);
  // The identity: 0 or the nearest point of the nearest 2 pi k sphere.
  const Vec3 dir = Vec3(-0.3, 0.8, 0.2).normalized();
  EXPECT_LT((map->from_quaternion(Vec4(1, 0, 0, 0), 2 * kPi * 1.1 * dir) - 2 * kPi * dir).norm(),
            1e-12);
  EXPECT_LT((map->from_quaternion(Vec4(-1, 0, 0, 0), 4 * kPi * 0.9 * dir) - 4 * kPi * dir).norm(),
            1e-12);
  EXPECT_LT(map->from_quaternion(Vec4(1, 0, 0, 0), 0.4 * dir).norm(), 1e-15);
}

// ---------------------------------------------------------------- registry

TEST(AttitudeRegistry, ListsTheBuiltins) {
  const std::vector<std::string> expected = {"euler_zyx", "lie_algebra", "stereographic"};
  EXPECT_EQ(map_names(), expected);
  for (const auto& e : builtin().entries()) {
    EXPECT_FALSE(e.description.empty()) << e.name;
    EXPECT_EQ(builtin().create(e.name)->description(), e.description);
  }
}

TEST(AttitudeRegistry, UnknownNameListsKnownOnes) {
  try {
    builtin().create("quaternion_magic");
    FAIL() << "expected UnknownNameError";
  } catch (const UnknownNameError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("quaternion_magic"), std::string::npos) << msg;
    for (const std::string& name : map_names())
      EXPECT_NE(msg.find(name), std::string::npos) << msg;
  }
}

TEST(AttitudeRegistry, ProcessWideRegistry) {
  AttitudeMapRegistry& global = attitude_maps();
  EXPECT_EQ(&global, &attitude_maps());
  EXPECT_EQ(global.kind(), "attitude map");
  if (!global.contains("stereographic")) register_builtin_attitude_maps(global);
  for (const std::string& name : map_names()) EXPECT_TRUE(global.contains(name)) << name;
  // A second registration of the same names is refused, not silently replaced.
  EXPECT_THROW(register_builtin_attitude_maps(global), std::runtime_error);
}

}  // namespace
}  // namespace omnitraj
