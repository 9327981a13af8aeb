#include "state/actuators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>

using namespace omnitraj;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWeight = 2.0 * 9.81;  // the default Vehicle's, N

Vec3 random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(rng), u(rng), u(rng));
}

std::vector<double> random_list(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

double wrap(double a) { return std::remainder(a, 2 * kPi); }

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// A wrench near hover (upright or upside down), where no tilt-rotor thrust is near zero.
void near_hover(std::mt19937& rng, Vec3& f, Vec3& tau) {
  f = Vec3(0, 0, rng() % 2 ? kWeight : -kWeight) + random_vec(rng, 5.0);
  tau = random_vec(rng, 1.0);
}

// The derivative of s(t) at 0 by central differences.
double central(const std::function<double(double)>& s, double h = 1e-6) {
  return (s(h) - s(-h)) / (2 * h);
}

void expect_refused(const Actuators& a, const std::string& path) {
  try {
    Allocation al(a);
    ADD_FAILURE() << "accepted, expected a refusal of " << path;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
  }
}

}  // namespace

TEST(ActuatorPresets, Geometry) {
  for (const Actuators& a : {fixed_tilt_hexarotor(), tilt_rotor_hexarotor()}) {
    ASSERT_EQ(a.rotors.size(), 6u);
    for (int i = 0; i < 6; ++i) {
      const Rotor& r = a.rotors[i];
      const double psi = i * kPi / 3;
      EXPECT_NEAR((r.position - 0.3 * Vec3(std::cos(psi), std::sin(psi), 0)).norm(), 0, 1e-12);
      EXPECT_NEAR(r.direction.norm(), 1.0, 1e-12);
      EXPECT_EQ(r.spin, i % 2 == 0 ? 1 : -1);
      EXPECT_EQ(r.f_min, 0.0);
      EXPECT_EQ(r.f_max, 15.0);
    }
  }
  const Actuators f = fixed_tilt_hexarotor();
  EXPECT_EQ(f.preset, "fixed_tilt_hexarotor");
  // Rotor 0 on +x turned +30 deg about +x: z goes towards -y. Rotor 1 at 60 deg, -30 deg.
  EXPECT_NEAR((f.rotors[0].direction - Vec3(0, -0.5, std::sqrt(0.75))).norm(), 0, 1e-12);
  EXPECT_NEAR((f.rotors[1].direction -
               Vec3(-0.5 * std::sin(kPi / 3), 0.5 * std::cos(kPi / 3), std::sqrt(0.75))).norm(),
              0, 1e-12);
  const Actuators t = tilt_rotor_hexarotor();
  EXPECT_EQ(t.preset, "tilt_rotor_hexarotor");
  EXPECT_EQ(t.tilt_rate_limit, 4.0);
  for (const Rotor& r : t.rotors) {
    EXPECT_TRUE(r.tilting);
    EXPECT_EQ(r.direction, Vec3::UnitZ());
    EXPECT_NEAR((r.tilt_axis - r.position / 0.3).norm(), 0, 1e-12);
    EXPECT_EQ(r.tilt_min, -kPi);
    EXPECT_EQ(r.tilt_max, kPi);
  }
}

TEST(ActuatorPresets, ByName) {
  EXPECT_EQ(actuator_preset("fixed_tilt_hexarotor").preset, "fixed_tilt_hexarotor");
  EXPECT_EQ(actuator_preset("tilt_rotor_hexarotor").preset, "tilt_rotor_hexarotor");
  try {
    actuator_preset("quadrotor");
    ADD_FAILURE() << "accepted an unknown preset";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("quadrotor"), std::string::npos) << m;
    EXPECT_NE(m.find("fixed_tilt_hexarotor"), std::string::npos) << m;
    EXPECT_NE(m.find("tilt_rotor_hexarotor"), std::string::npos) << m;
  }
}

TEST(Allocation, Shapes) {
  const Allocation f(fixed_tilt_hexarotor()), t(tilt_rotor_hexarotor());
  EXPECT_FALSE(f.tilting());
  EXPECT_TRUE(t.tilting());
  EXPECT_EQ(f.rotors(), 6);
  EXPECT_EQ(t.rotors(), 6);
  EXPECT_EQ(f.pinv().rows(), 6);
  EXPECT_EQ(t.pinv().rows(), 12);
  EXPECT_EQ(t.matrix().cols(), 12);
  // A right inverse, and the minimum-norm one: P = M^T (M M^T)^-1.
  for (const Allocation* al : {&f, &t}) {
    const MatX& M = al->matrix();
    EXPECT_NEAR((M * al->pinv() - MatX::Identity(6, 6)).norm(), 0, 1e-12);
    const MatX P = M.transpose() * (M * M.transpose()).inverse();
    EXPECT_NEAR((al->pinv() - P).norm(), 0, 1e-12);
  }
}

// Column 0 of the tilt-rotor map by hand: rotor 0 at (0.3, 0, 0), n = z, spin +1, c = 0.016:
// [z; p x z - c z] = [0, 0, 1, 0, -0.3, -0.016]; m = x cross z = -y: [0, -1, 0, 0, 0, -0.3 + 0.016]
// (p x -y = -0.3 z, the drag torque -c (-y) = +0.016 y).
TEST(Allocation, ColumnsByHand) {
  const Allocation t(tilt_rotor_hexarotor());
  Eigen::Matrix<double, 6, 1> u0, v0;
  u0 << 0, 0, 1, 0, -0.3, -0.016;
  v0 << 0, -1, 0, 0, 0.016, -0.3;
  EXPECT_NEAR((t.matrix().col(0) - u0).norm(), 0, 1e-15);
  EXPECT_NEAR((t.matrix().col(1) - v0).norm(), 0, 1e-15);
}

TEST(Allocation, WrenchRoundTrip) {
  std::mt19937 rng(1);
  for (const Actuators& a : {fixed_tilt_hexarotor(), tilt_rotor_hexarotor()}) {
    const Allocation al(a);
    for (int k = 0; k < 500; ++k) {
      const Vec3 f = random_vec(rng, 30.0), tau = random_vec(rng, 3.0);
      const RotorCommands c = al.allocate(f, tau);
      ASSERT_EQ(c.thrust.size(), 6u);
      ASSERT_EQ(c.tilt.size(), al.tilting() ? 6u : 0u);
      Vec3 f2, tau2;
      al.wrench(c, f2, tau2);
      EXPECT_NEAR((f2 - f).norm(), 0, 1e-9) << a.preset;
      EXPECT_NEAR((tau2 - tau).norm(), 0, 1e-9) << a.preset;
    }
  }
}

// Commands whose x lies in the row space of the map (x = M^T y) are the minimum-norm ones for
// their wrench, so they come back unchanged; adding a null-space part gives a longer x that
// comes back as the shorter one.
TEST(Allocation, CommandRoundTrip) {
  std::mt19937 rng(2);
  for (const Actuators& a : {fixed_tilt_hexarotor(), tilt_rotor_hexarotor()}) {
    const Allocation al(a);
    const MatX& M = al.matrix();
    const MatX null_proj = MatX::Identity(M.cols(), M.cols()) - al.pinv() * M;
    for (int k = 0; k < 200; ++k) {
      Eigen::Matrix<double, 6, 1> y;
      y << random_vec(rng, 5.0), random_vec(rng, 5.0);
      VecX x = M.transpose() * y;
      RotorCommands c;
      for (int i = 0; i < al.rotors(); ++i) {
        if (al.tilting()) {
          c.thrust.push_back(std::hypot(x[2 * i], x[2 * i + 1]));
          c.tilt.push_back(std::atan2(x[2 * i + 1], x[2 * i]));
        } else {
          c.thrust.push_back(x[i]);
        }
      }
      Vec3 f, tau;
      al.wrench(c, f, tau);
      const RotorCommands back = al.allocate(f, tau);
      for (int i = 0; i < al.rotors(); ++i) {
        EXPECT_NEAR(back.thrust[i], c.thrust[i], 1e-9) << a.preset;
        if (al.tilting() && c.thrust[i] > 1e-3) {
          EXPECT_NEAR(wrap(back.tilt[i] - c.tilt[i]), 0, 1e-9);
        }
      }
      if (!al.tilting()) continue;  // square map: no null space
      const VecX z = null_proj * VecX::NullaryExpr(M.cols(), [&] { return double(rng() % 7) - 3; });
      ASSERT_GT(z.norm(), 1e-3);
      const VecX longer = x + z;
      VecX back_x = al.pinv() * (M * longer);
      EXPECT_NEAR((back_x - x).norm(), 0, 1e-9);
      EXPECT_LT(back_x.norm(), longer.norm());
    }
  }
}

// Level hover: sum_i T d_i = 6 T cos 30 z (the horizontal parts cancel: the alternating tilt
// sum_i (-1)^i (e_i x z) is 0) and the torques cancel pairwise, so equal thrusts
// T = m g / (6 cos 30 deg) = 19.62 / 5.19615 = 3.77587 N solve it, and with 6 rotors (a square,
// invertible map) they are the only solution.
TEST(Allocation, FixedTiltLevelHover) {
  const Allocation al(fixed_tilt_hexarotor());
  const RotorCommands c = al.allocate(Vec3(0, 0, kWeight), Vec3::Zero());
  EXPECT_TRUE(c.tilt.empty());
  for (double T : c.thrust) {
    EXPECT_NEAR(T, kWeight / (6 * std::cos(kPi / 6)), 1e-12);
    EXPECT_NEAR(T, 3.77587, 1e-5);
  }
}

// The header's claim: it hovers within 0..15 N at 15 deg of tilt, whichever way it leans.
TEST(Allocation, FixedTiltHoversNearLevel) {
  const Actuators a = fixed_tilt_hexarotor();
  const Allocation al(a);
  const double th = 15 * kPi / 180;
  for (int k = 0; k < 72; ++k) {
    const double phi = k * 5 * kPi / 180;
    const Vec3 f = kWeight * Vec3(std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi),
                                  std::cos(th));
    for (double T : al.allocate(f, Vec3::Zero()).thrust) {
      EXPECT_GE(T, a.rotors[0].f_min);
      EXPECT_LE(T, a.rotors[0].f_max);
    }
  }
  // Upside down it would need negative thrusts.
  double lowest = 1e9;
  for (double T : al.allocate(Vec3(0, 0, -kWeight), Vec3::Zero()).thrust)
    lowest = std::min(lowest, T);
  EXPECT_LT(lowest, 0);
}

// For a pure force f the minimum-norm tilt-rotor allocation is u_i = f_z / 6,
// v_i = f . m_i / 3 with m_i = e_i x z = (sin psi_i, -cos psi_i, 0) (see the header).
TEST(Allocation, TiltRotorHover) {
  const Actuators a = tilt_rotor_hexarotor();
  const Allocation al(a);
  // Upright: T = m g / 6, no tilt.
  RotorCommands c = al.allocate(Vec3(0, 0, kWeight), Vec3::Zero());
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(c.thrust[i], kWeight / 6, 1e-12);
    EXPECT_NEAR(c.tilt[i], 0, 1e-12);
  }
  // Upside down: every rotor turned half a turn.
  c = al.allocate(Vec3(0, 0, -kWeight), Vec3::Zero());
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(c.thrust[i], kWeight / 6, 1e-12);
    EXPECT_NEAR(std::abs(c.tilt[i]), kPi, 1e-12);
  }
  // On its side, f_b along +x: v_i = m g sin psi_i / 3, so rotors 1, 2 tilt +90 deg, rotors
  // 4, 5 -90 deg, each with m g sin 60 / 3 = 5.66 N, and rotors 0 and 3 idle.
  c = al.allocate(Vec3(kWeight, 0, 0), Vec3::Zero());
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(std::isfinite(c.thrust[i]) && std::isfinite(c.tilt[i]));
    EXPECT_NEAR(c.thrust[i], kWeight * std::abs(std::sin(i * kPi / 3)) / 3, 1e-12);
  }
  EXPECT_NEAR(c.thrust[1], 5.6638, 1e-4);
  for (int i : {1, 2}) EXPECT_NEAR(c.tilt[i], kPi / 2, 1e-12);
  for (int i : {4, 5}) EXPECT_NEAR(c.tilt[i], -kPi / 2, 1e-12);
  // Any attitude: T_i <= m g / 3 = 6.54 N, under f_max.
  std::mt19937 rng(3);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 f = kWeight * random_vec(rng, 1.0).normalized();
    for (double T : al.allocate(f, Vec3::Zero()).thrust) {
      EXPECT_LE(T, kWeight / 3 + 1e-12);
      EXPECT_LT(T, a.rotors[0].f_max / 2);
    }
  }
}

TEST(Allocation, ThrustVjp) {
  std::mt19937 rng(4);
  for (const Actuators& a : {fixed_tilt_hexarotor(), tilt_rotor_hexarotor()}) {
    const Allocation al(a);
    for (int k = 0; k < 50; ++k) {
      Vec3 f, tau;
      near_hover(rng, f, tau);
      const std::vector<double> w = random_list(rng, 6);
      const Vec3 f0 = random_vec(rng, 1.0), t0 = random_vec(rng, 1.0);
      Vec3 df = f0, dtau = t0;  // it adds
      al.thrust_vjp(f, tau, w, df, dtau);
      const Vec3 pf = random_vec(rng, 1.0), pt = random_vec(rng, 1.0);
      const double fd = central(
          [&](double h) { return dot(w, al.allocate(f + h * pf, tau + h * pt).thrust); });
      EXPECT_NEAR((df - f0).dot(pf) + (dtau - t0).dot(pt), fd, 1e-6) << a.preset;
    }
  }
}

TEST(Allocation, TiltVjp) {
  std::mt19937 rng(5);
  const Allocation al(tilt_rotor_hexarotor());
  for (int k = 0; k < 50; ++k) {
    Vec3 f, tau;
    near_hover(rng, f, tau);
    const std::vector<double> w = random_list(rng, 6);
    const Vec3 f0 = random_vec(rng, 1.0), t0 = random_vec(rng, 1.0);
    Vec3 df = f0, dtau = t0;
    al.tilt_vjp(f, tau, w, df, dtau);
    const Vec3 pf = random_vec(rng, 1.0), pt = random_vec(rng, 1.0);
    const std::vector<double> base = al.allocate(f, tau).tilt;
    const double fd = central([&](double h) {
      // Differences from the base tilt, wrapped: upside down the tilts are near +-pi.
      const std::vector<double> t = al.allocate(f + h * pf, tau + h * pt).tilt;
      double s = 0;
      for (int i = 0; i < 6; ++i) s += w[i] * wrap(t[i] - base[i]);
      return s;
    });
    EXPECT_NEAR((df - f0).dot(pf) + (dtau - t0).dot(pt), fd, 1e-6);
  }
}

// The tilt rate is d/dt alpha(f + t f', tau + t tau').
TEST(Allocation, TiltRates) {
  std::mt19937 rng(6);
  const Allocation al(tilt_rotor_hexarotor());
  for (int k = 0; k < 50; ++k) {
    Vec3 f, tau;
    near_hover(rng, f, tau);
    const Vec3 fd_dt = random_vec(rng, 10.0), taud_dt = random_vec(rng, 2.0);
    const std::vector<double> rate = al.tilt_rates(f, tau, fd_dt, taud_dt);
    const std::vector<double> base = al.allocate(f, tau).tilt;
    ASSERT_EQ(rate.size(), 6u);
    for (int i = 0; i < 6; ++i) {
      const double fd = central([&](double h) {
        return wrap(al.allocate(f + h * fd_dt, tau + h * taud_dt).tilt[i] - base[i]);
      });
      EXPECT_NEAR(rate[i], fd, 1e-6);
    }
  }
  const Allocation fixed(fixed_tilt_hexarotor());
  EXPECT_TRUE(fixed.tilt_rates(Vec3(0, 0, kWeight), Vec3::Zero(), Vec3::UnitX(), Vec3::Zero())
                  .empty());
}

// Rolling while hovering at 0.8 rad/s (the header's tilt-rate claim): f_b = m g (0, sin th,
// cos th) with th' = 0.8 turns the tilts of rotors 0 and 3 at 2 * 0.8 rad/s at level.
TEST(Allocation, TiltRatesWhenRolling) {
  const Allocation al(tilt_rotor_hexarotor());
  double fastest = 0;
  for (int k = 0; k <= 360; ++k) {
    const double th = k * kPi / 180;
    const Vec3 f = kWeight * Vec3(0, std::sin(th), std::cos(th));
    const Vec3 fd = 0.8 * kWeight * Vec3(0, std::cos(th), -std::sin(th));
    for (double r : al.tilt_rates(f, Vec3::Zero(), fd, Vec3::Zero()))
      fastest = std::max(fastest, std::abs(r));
  }
  EXPECT_NEAR(fastest, 1.6, 1e-9);
}

TEST(Allocation, TiltRateVjp) {
  std::mt19937 rng(7);
  const Allocation al(tilt_rotor_hexarotor());
  for (int k = 0; k < 50; ++k) {
    Vec3 f, tau;
    near_hover(rng, f, tau);
    const Vec3 f1 = random_vec(rng, 10.0), t1 = random_vec(rng, 2.0);
    const std::vector<double> w = random_list(rng, 6);
    Vec3 g[4] = {random_vec(rng, 1.0), random_vec(rng, 1.0), random_vec(rng, 1.0),
                 random_vec(rng, 1.0)};
    const Vec3 g0[4] = {g[0], g[1], g[2], g[3]};
    al.tilt_rate_vjp(f, tau, f1, t1, w, g[0], g[1], g[2], g[3]);
    Vec3 p[4];
    for (Vec3& v : p) v = random_vec(rng, 1.0);
    const double fd = central([&](double h) {
      return dot(w, al.tilt_rates(f + h * p[0], tau + h * p[1], f1 + h * p[2], t1 + h * p[3]));
    });
    double analytic = 0;
    for (int j = 0; j < 4; ++j) analytic += (g[j] - g0[j]).dot(p[j]);
    EXPECT_NEAR(analytic, fd, 1e-6 * std::max(1.0, std::abs(fd)));
  }
}

// On its side (f_b along +x) rotors 0 and 3 have no thrust: their gradients are taken as 0.
TEST(Allocation, ZeroThrustGradientsAreZero) {
  const Allocation al(tilt_rotor_hexarotor());
  const Vec3 f(kWeight, 0, 0), tau = Vec3::Zero();
  ASSERT_LE(al.allocate(f, tau).thrust[0], Allocation::kZeroThrust);
  const std::vector<double> only0 = {1, 0, 0, 0, 0, 0};
  Vec3 df = Vec3::Zero(), dtau = Vec3::Zero(), ddf = Vec3::Zero(), ddtau = Vec3::Zero();
  al.thrust_vjp(f, tau, only0, df, dtau);
  al.tilt_vjp(f, tau, only0, df, dtau);
  al.tilt_rate_vjp(f, tau, Vec3::UnitY(), Vec3::UnitZ(), only0, df, dtau, ddf, ddtau);
  EXPECT_EQ(df, Vec3::Zero());
  EXPECT_EQ(dtau, Vec3::Zero());
  EXPECT_EQ(ddf, Vec3::Zero());
  EXPECT_EQ(ddtau, Vec3::Zero());
  EXPECT_EQ(al.tilt_rates(f, tau, Vec3::UnitY(), Vec3::UnitZ())[0], 0.0);
  // Rotor 1 has thrust, so its gradient is not 0.
  al.tilt_vjp(f, tau, {0, 1, 0, 0, 0, 0}, df, dtau);
  EXPECT_GT(df.norm() + dtau.norm(), 0.01);
}

TEST(Allocation, SizeMismatchRefused) {
  const Allocation f(fixed_tilt_hexarotor()), t(tilt_rotor_hexarotor());
  Vec3 a, b, c, d;
  EXPECT_THROW(f.wrench({{1, 2, 3}, {}}, a, b), std::invalid_argument);
  EXPECT_THROW(f.wrench({std::vector<double>(6, 1.0), std::vector<double>(6, 0.0)}, a, b),
               std::invalid_argument);
  EXPECT_THROW(t.wrench({std::vector<double>(6, 1.0), {}}, a, b), std::invalid_argument);
  EXPECT_THROW(f.thrust_vjp(a, b, {1.0}, c, d), std::invalid_argument);
  EXPECT_THROW(f.tilt_vjp(a, b, std::vector<double>(6, 1.0), c, d), std::invalid_argument);
  EXPECT_THROW(t.tilt_vjp(a, b, {}, c, d), std::invalid_argument);
  EXPECT_THROW(t.tilt_rate_vjp(a, b, a, b, {1.0}, a, b, c, d), std::invalid_argument);
  // Fixed-tilt: empty dtilt / drate add nothing.
  Vec3 g = Vec3::Ones(), h = Vec3::Ones();
  f.tilt_vjp(Vec3::UnitZ(), Vec3::Zero(), {}, g, h);
  EXPECT_EQ(g, Vec3::Ones());
}

TEST(Allocation, Validation) {
  const Actuators fixed = fixed_tilt_hexarotor(), tilt = tilt_rotor_hexarotor();
  const double nan = std::nan(""), inf = INFINITY;
  auto with = [](Actuators a, const std::function<void(Actuators&)>& edit) {
    edit(a);
    return a;
  };
  expect_refused(with(fixed, [](Actuators& a) { a.rotors.clear(); }), "rotors");
  expect_refused(with(fixed, [&](Actuators& a) { a.rotors[2].position.y() = nan; }),
                 "rotors[2].position");
  expect_refused(with(fixed, [&](Actuators& a) { a.rotors[1].direction.x() = nan; }),
                 "rotors[1].direction");
  expect_refused(with(fixed, [&](Actuators& a) { a.rotors[3].f_max = inf; }), "rotors[3].f_max");
  expect_refused(with(fixed, [&](Actuators& a) { a.rotors[3].f_min = nan; }), "rotors[3].f_min");
  expect_refused(with(fixed, [&](Actuators& a) { a.rotors[0].drag_ratio = nan; }),
                 "rotors[0].drag_ratio");
  expect_refused(with(fixed, [&](Actuators& a) { a.rotors[0].thrust_coefficient = inf; }),
                 "rotors[0].thrust_coefficient");
  expect_refused(with(tilt, [&](Actuators& a) { a.rotors[4].tilt_axis.z() = nan; }),
                 "rotors[4].tilt_axis");
  expect_refused(with(tilt, [&](Actuators& a) { a.rotors[4].tilt_min = nan; }),
                 "rotors[4].tilt_min");
  expect_refused(with(fixed, [&](Actuators& a) { a.tilt_rate_limit = nan; }), "tilt_rate_limit");
  expect_refused(with(fixed, [&](Actuators& a) { a.motor_time_constant = inf; }),
                 "motor_time_constant");
  // Not unit within 1e-6 (1e-7 off is accepted: it is not normalised, just tolerated).
  expect_refused(with(fixed, [](Actuators& a) { a.rotors[5].direction *= 1.001; }),
                 "rotors[5].direction");
  EXPECT_NO_THROW(Allocation(with(fixed, [](Actuators& a) { a.rotors[5].direction *= 1 + 1e-7; })));
  expect_refused(with(tilt, [](Actuators& a) { a.rotors[2].tilt_axis *= 0.5; }),
                 "rotors[2].tilt_axis");
  expect_refused(with(tilt, [](Actuators& a) { a.rotors[2].tilt_axis = Vec3(0, 0.6, 0.8); }),
                 "rotors[2].tilt_axis");
  expect_refused(with(fixed, [](Actuators& a) { a.rotors[1].position = Vec3(0, 0, 5e-4); }),
                 "rotors[1].position");
  expect_refused(with(fixed, [](Actuators& a) { a.rotors[0].f_min = -1; }), "rotors[0].f_min");
  expect_refused(with(fixed, [](Actuators& a) { a.rotors[0].f_max = 0; }), "rotors[0].f_max");
  expect_refused(with(fixed, [](Actuators& a) { a.rotors[0].thrust_coefficient = 0; }),
                 "rotors[0].thrust_coefficient");
  expect_refused(with(tilt, [](Actuators& a) {
                   a.rotors[3].tilt_min = 1;
                   a.rotors[3].tilt_max = 0.5;
                 }),
                 "rotors[3].tilt_min");
  expect_refused(with(tilt, [](Actuators& a) { a.rotors[3].tilt_max = 4; }), "rotors[3].tilt_max");
  expect_refused(with(tilt, [](Actuators& a) { a.rotors[3].tilt_min = -4; }), "rotors[3].tilt_min");
  expect_refused(with(fixed, [](Actuators& a) { a.rotors[4].spin = 0; }), "rotors[4].spin");
  expect_refused(with(fixed, [](Actuators& a) { a.rotors[4].spin = 2; }), "rotors[4].spin");
  expect_refused(with(fixed, [](Actuators& a) { a.rotors[4].drag_ratio = -0.01; }),
                 "rotors[4].drag_ratio");
  expect_refused(with(fixed, [](Actuators& a) { a.tilt_rate_limit = -1; }), "tilt_rate_limit");
  expect_refused(with(fixed, [](Actuators& a) { a.motor_time_constant = -0.01; }),
                 "motor_time_constant");
  expect_refused(with(tilt, [](Actuators& a) { a.rotors[5].tilting = false; }),
                 "rotors[5].tilting");
  // The tilt fields of a fixed rotor are unused, so not checked.
  EXPECT_NO_THROW(Allocation(with(fixed, [&](Actuators& a) { a.rotors[0].tilt_axis.x() = nan; })));
}

TEST(Allocation, RankDeficientRefused) {
  // A quadrotor-like layout: coplanar, all thrusting along z, so no horizontal force: rank 4.
  Actuators quad;
  for (int i = 0; i < 4; ++i) {
    Rotor r;
    const double psi = i * kPi / 2;
    r.position = 0.25 * Vec3(std::cos(psi), std::sin(psi), 0);
    r.f_max = 10;
    r.spin = i % 2 ? -1 : 1;
    quad.rotors.push_back(r);
  }
  try {
    Allocation al(quad);
    ADD_FAILURE() << "accepted a quadrotor";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("rotors: the rotors cannot produce every wrench: rank 4 of 6", 0), 0u)
        << e.what();
  }
  // The hexarotor with its rotors untilted: still rank 4, for all its 6 rotors.
  Actuators flat = fixed_tilt_hexarotor();
  for (Rotor& r : flat.rotors) r.direction = Vec3::UnitZ();
  expect_refused(flat, "rotors");
  // Every rotor of the tilt-rotor turning about the same axis x: the forces stay in the y-z
  // plane, so there is no force along x.
  Actuators same_axis = tilt_rotor_hexarotor();
  for (Rotor& r : same_axis.rotors) r.tilt_axis = Vec3::UnitX();
  expect_refused(same_axis, "rotors");
}
