// The tilt_rate term (penalties/tilt_rate) and what it is built on: the time derivatives of
// the body force and torque (penalties/body_wrench) against differences along a flight and
// their VJPs field by field; the rate against the time derivative of the allocation's own tilt
// angles, against Allocation::tilt_rates and against a roll worked out by hand; the gradient
// checker through each attitude map's third order; and the refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "attitude_calls.hpp"
#include "penalties/body_wrench.hpp"
#include "penalties/penalty.hpp"
#include "penalties/tilt_rate.hpp"
#include "plugins/builtins.hpp"
#include "problem/scenarios.hpp"
#include "state/actuators.hpp"
#include "verify/finite_difference.hpp"
#include "verify/gradient_checker.hpp"

#include "support/rotor_fixture.hpp"
#include "support/state_fields.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;
using testing::field;
using testing::kStateFields;
using testing::zero_gradient;

constexpr double kPi = 3.14159265358979323846;

// The tilt-rotor preset with a non-diagonal inertia unless said otherwise; terms by name.
struct Fixture : testing::RotorFixture {
  explicit Fixture(const std::string& preset = "tilt_rotor_hexarotor", bool skew = true)
      : RotorFixture(preset, skew) {}
  std::unique_ptr<Penalty> make(json params) const {
    return RotorFixture::make("tilt_rate", std::move(params));
  }
};

// A flight: quartic position and attitude parameter in time, the attitude through `map`'s
// third order, so that every field of the state is the time derivative of the one before.
struct Flight {
  Flight(std::mt19937& rng, const AttitudeMap& map) : map_(map) {
    std::normal_distribution<double> n(0.0, 1.0);
    for (int k = 0; k < 5; ++k) {
      const double scale = k == 0 ? 1.0 : 0.6 / k;
      pc[k] = scale * Vec3(n(rng), n(rng), n(rng));
      sc[k] = scale * Vec3(n(rng), n(rng), n(rng));
    }
  }
  // d^k/dt^k of sum_m c_m t^m.
  static Vec3 derivative(const Vec3 c[5], double t, int k) {
    Vec3 out = Vec3::Zero();
    for (int m = k; m < 5; ++m) {
      double f = 1.0;
      for (int r = 0; r < k; ++r) f *= m - r;
      out += f * std::pow(t, m - k) * c[m];
    }
    return out;
  }
  SampleState at(double t) const {
    SampleState s;
    s.t = t;
    s.p = derivative(pc, t, 0);
    s.v = derivative(pc, t, 1);
    s.a = derivative(pc, t, 2);
    s.j = derivative(pc, t, 3);
    AttitudeState a;
    forward3(map_, derivative(sc, t, 0), derivative(sc, t, 1), derivative(sc, t, 2),
                      derivative(sc, t, 3), a, s.omega_ddot);
    s.q = a.q;
    s.R = a.R;
    s.omega = a.omega;
    s.omega_dot = a.omega_dot;
    return s;
  }
  Vec3 pc[5], sc[5];
  const AttitudeMap& map_;
};

template <class F>
Vec3 time_derivative(F f, double t) {
  const double h = 1e-4;
  return (8.0 * (f(t + h) - f(t - h)) - (f(t + 2 * h) - f(t - 2 * h))) / (12.0 * h);
}

TEST(BodyWrenchRate, IsTheTimeDerivativeOfTheWrenchAlongAFlight) {
  const Fixture fx;
  const RigidBody body = fx.body();
  const auto map = attitude_maps().create("stereographic");
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const Flight flight(rng, *map);
    for (double t : {0.0, 0.37}) {
      const SampleState s = flight.at(t);
      const Vec3 df = time_derivative([&](double u) -> Vec3 { return body_force(body, flight.at(u)); }, t);
      const Vec3 dtau =
          time_derivative([&](double u) -> Vec3 { return body_torque(body, flight.at(u)); }, t);
      EXPECT_LT((body_force_rate(body, s) - df).norm(), 1e-7 * std::max(1.0, df.norm()))
          << "trial " << trial;
      EXPECT_LT((body_torque_rate(body, s) - dtau).norm(), 1e-7 * std::max(1.0, dtau.norm()))
          << "trial " << trial << ": " << body_torque_rate(body, s).transpose() << " vs "
          << dtau.transpose();
    }
  }
}

// A random state with every field set (R a rotation; the VJPs treat the fields as independent).
SampleState random_state(std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  auto v = [&] { return Vec3(n(rng), n(rng), n(rng)); };
  SampleState s;
  s.p = Vec3(0, 0, 1) + v();
  s.v = v();
  s.a = 3.0 * v();
  s.j = 5.0 * v();
  s.q = Vec4(n(rng), n(rng), n(rng), n(rng)).normalized();
  s.R = Eigen::Quaterniond(s.q[0], s.q[1], s.q[2], s.q[3]).toRotationMatrix();
  s.omega = v();
  s.omega_dot = 2.0 * v();
  s.omega_ddot = 4.0 * v();
  return s;
}

TEST(BodyWrenchRate, VectorJacobianProductsMatchDifferencesFieldByField) {
  const Fixture fx;
  const RigidBody body = fx.body();
  std::mt19937 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const SampleState s = random_state(rng);
    const Vec3 w = random_state(rng).v;
    StateGradient gf = zero_gradient(), gt = zero_gradient();
    add_body_force_rate_vjp(body, s, w, gf);
    add_body_torque_rate_vjp(body, s, w, gt);
    for (int k = 0; k < kStateFields; ++k) {
      auto along = [&](auto rate) {
        return [&, rate](double u) {
          SampleState t = s;
          field(t, k) = u;
          return w.dot(rate(body, t));
        };
      };
      const double x = field(const_cast<SampleState&>(s), k);
      const double fd_f = testing::five_point(along(body_force_rate), x, 1e-4);
      const double fd_t = testing::five_point(along(body_torque_rate), x, 1e-4);
      EXPECT_LT(testing::relative_error(field(gf, k), fd_f), 1e-8) << "force rate, field " << k;
      EXPECT_LT(testing::relative_error(field(gt, k), fd_t), 1e-8) << "torque rate, field " << k;
    }
  }
}

// The smallest thrust of the allocation at s: near zero the tilt turns as 1/T.
double least_thrust(const Fixture& fx, const SampleState& s) {
  const RotorCommands c = fx.allocate(s);
  return *std::min_element(c.thrust.begin(), c.thrust.end());
}

// The rate is d/dt of the tilt the allocation itself gives (Allocation::allocate along the
// flight, differenced in time), and Allocation::tilt_rates' own formula.
TEST(TiltRate, IsTheTimeDerivativeOfTheAllocatedTilt) {
  const Fixture fx;
  const Allocation allocation(fx.vehicle.actuators);
  const RigidBody body = fx.body();
  auto term = fx.make({{"max", 1.0}});
  const auto& rate = dynamic_cast<const TiltRateLimit&>(*term);
  std::mt19937 rng(3);
  int checked = 0;
  for (const char* name : {"stereographic", "euler_zyx", "lie_algebra"}) {
    const auto map = attitude_maps().create(name);
    for (int trial = 0; trial < 15; ++trial) {
      const Flight flight(rng, *map);
      const double t = 0.21;
      const SampleState s = flight.at(t);
      if (least_thrust(fx, s) < 0.3) continue;
      ++checked;
      const std::vector<double> formula = allocation.tilt_rates(
          body_force(body, s), body_torque(body, s), body_force_rate(body, s),
          body_torque_rate(body, s));
      for (int i = 0; i < rate.rotors(); ++i) {
        // The tilt near t, unwrapped onto the branch of the tilt at t.
        const double centre = allocation.allocate(body_force(body, s), body_torque(body, s)).tilt[i];
        auto tilt = [&](double u) {
          const SampleState x = flight.at(u);
          double a = allocation.allocate(body_force(body, x), body_torque(body, x)).tilt[i];
          return a + 2.0 * kPi * std::round((centre - a) / (2.0 * kPi));
        };
        const double h = 1e-5;
        const double fd = (8.0 * (tilt(t + h) - tilt(t - h)) - (tilt(t + 2 * h) - tilt(t - 2 * h))) /
                          (12.0 * h);
        EXPECT_LT(testing::relative_error(rate.rate(s, i), fd), 1e-6)
            << name << " trial " << trial << " rotor " << i << ": " << rate.rate(s, i) << " vs "
            << fd;
        EXPECT_NEAR(rate.rate(s, i), formula[i], 1e-9 * std::max(1.0, std::abs(formula[i])));
      }
    }
  }
  EXPECT_GT(checked, 30);
}

// Hovering level while rolling at a constant rate w about the body x axis (a principal axis of
// the diagonal inertia, so no torque): f_b = m g (0, sin phi, cos phi), and rotor i's minimum-
// norm components are u = f_z / 6, v = f . (e_i x z) / 3 = -m g sin phi cos psi_i / 3, so at
// phi = 0 its tilt turns at (u v' - v u') / u^2 = -2 w cos psi_i.
TEST(TiltRate, ARollWhileHoveringByHand) {
  Fixture fx("tilt_rotor_hexarotor", /*skew=*/false);
  ASSERT_TRUE(fx.vehicle.inertia.isDiagonal());
  SampleState s;
  s.p = Vec3(0, 0, 1);
  s.v = s.a = s.j = Vec3::Zero();
  s.q = Vec4(1, 0, 0, 0);
  s.R = Mat3::Identity();
  const double w = 0.8;
  s.omega = Vec3(w, 0, 0);
  s.omega_dot = s.omega_ddot = Vec3::Zero();
  auto term = fx.make({{"max", 1.0}});
  const auto& rate = dynamic_cast<const TiltRateLimit&>(*term);
  double expected_f = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double expected = -2.0 * w * std::cos(kPi / 3.0 * i);
    EXPECT_NEAR(rate.rate(s, i), expected, 1e-12) << "rotor " << i;
    expected_f += std::pow(std::max(std::abs(expected) - 1.0, 0.0), 3);
  }
  // Rotors 0 and 3 turn at 1.6 rad/s, 0.6 over; the others at 0.8, inside.
  StateGradient g = zero_gradient();
  EXPECT_NEAR(term->evaluate(s, 1.0, g), 2.0 * std::pow(0.6, 3), 1e-12);
  EXPECT_NEAR(term->evaluate(s, 1.0, g), expected_f, 1e-12);
  EXPECT_NEAR(term->violation(s), 0.6, 1e-12);
  EXPECT_EQ(term->unit(), "rad/s");
  EXPECT_DOUBLE_EQ(term->limit(), 1.0);
  // The preset's own limit, 4 rad/s, is the default.
  auto preset = fx.make(json::object());
  EXPECT_DOUBLE_EQ(preset->limit(), 4.0);
  EXPECT_NEAR(preset->violation(s), 1.6 - 4.0, 1e-12);
}

// The plugin authors' checker on random flat points through each map's third order: the state
// gradient, the gradient through the third-order backward (sigma .. sigma'''), the residual rows, and the
// contract (including that nothing beyond needs() is read).
TEST(TiltRate, PassesTheGradientCheckerThroughEveryMap) {
  const Fixture fx;
  auto term = fx.make({{"max", 0.6}});
  EXPECT_EQ(term->needs(), unsigned(kNeedAttitude | kNeedAngularVelocity | kNeedAngularAcceleration |
                                    kNeedAngularJerk | kNeedJerk));
  for (const char* name : {"stereographic", "euler_zyx", "lie_algebra"}) {
    const auto map = attitude_maps().create(name);
    testing::FlatPoint centre;
    centre.p = Vec3(0.0, 0.0, 1.0);
    std::vector<testing::FlatPoint> points;
    for (const auto& x : testing::random_points({centre}, *map, 150, 11))
      if (least_thrust(fx, testing::state_at(x, *map)) > 0.3) points.push_back(x);
    ASSERT_GT(points.size(), 40u) << name;
    const testing::TermCheck check = testing::check_term("tilt_rate", *term, *map, points);
    EXPECT_TRUE(check.ok()) << name << "\n" << check.describe();
    EXPECT_GT(check.active, 10) << name << "\n" << check.describe();
    EXPECT_TRUE(check.has_residuals);
    EXPECT_LT(check.active, static_cast<int>(points.size())) << "some points should be inside";
  }
}

// At zero thrust the tilt is set by rounding: rate and gradient are 0 there (as Allocation).
TEST(TiltRate, ZeroAtZeroThrust) {
  const Fixture fx("tilt_rotor_hexarotor", false);
  SampleState s;
  s.p = Vec3(0, 0, 1);
  s.v = s.j = Vec3::Zero();
  s.a = Vec3(0, 0, -9.81);  // free fall: no force at all
  s.q = Vec4(1, 0, 0, 0);
  s.R = Mat3::Identity();
  s.omega = s.omega_dot = s.omega_ddot = Vec3::Zero();
  s.j = Vec3(1, 2, 3);
  auto term = fx.make({{"max", 0.1}});
  StateGradient g = zero_gradient();
  EXPECT_EQ(term->evaluate(s, 1.0, g), 0.0);
  for (int k = 0; k < kStateFields; ++k) EXPECT_EQ(field(g, k), 0.0) << k;
  EXPECT_DOUBLE_EQ(term->violation(s), -0.1);
}

// A NaN in the state (omega_ddot from a map without the third order, say) is never "inside".
TEST(TiltRate, ANotANumberStateIsNeverWithinTheLimit) {
  const Fixture fx;
  auto term = fx.make({{"max", 1.0}});
  std::mt19937 rng(9);
  SampleState s = random_state(rng, 0.3);
  s.omega_ddot.setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(std::isnan(term->violation(s)));
  s = random_state(rng, 0.3);
  s.a.setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(std::isnan(term->violation(s)));
}

std::string error_of(const Fixture& fx, json params) {
  try {
    fx.make(std::move(params));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TiltRate, Refusals) {
  auto has = [](const Fixture& fx, json params, const std::string& text) {
    const std::string e = error_of(fx, std::move(params));
    EXPECT_NE(e.find(text), std::string::npos) << e;
  };
  has(Fixture(""), json::object(),
      "test.json: penalties[0].type: tilt_rate needs vehicle.actuators (a preset or rotors");
  has(Fixture("fixed_tilt_hexarotor"), json::object(),
      "penalties[0].type: tilt_rate needs tilting rotors, but vehicle.actuators (preset "
      "fixed_tilt_hexarotor) has fixed-tilt rotors");
  Fixture none;
  none.vehicle.actuators.tilt_rate_limit = 0.0;
  has(none, json::object(),
      "penalties[0].type: tilt_rate needs a limit: vehicle.actuators.tilt_rate_limit is 0 "
      "(none); set it, or give the term a 'max' (rad/s)");
  has(none, {{"max", 2.0}}, "(no error)");
  const Fixture fx;
  has(fx, {{"max", 0.0}}, "penalties[0].max: must be a positive number of rad/s (got 0)");
  has(fx, {{"max", -1.0}}, "penalties[0].max: must be a positive number of rad/s");
  has(fx, {{"max", "fast"}}, "penalties[0].max: must be a number");
  has(fx, {{"min", 1.0}}, "penalties[0].min: is not a known key");
  Fixture bad;
  bad.vehicle.actuators.rotors[3].f_max = -1.0;
  has(bad, json::object(), "penalties[0].type: tilt_rate: vehicle.actuators.rotors[3].f_max");
  // Made directly.
  EXPECT_THROW(TiltRateLimit(fx.body(), fx.vehicle.actuators, 0.0), std::invalid_argument);
  EXPECT_THROW(TiltRateLimit(fx.body(), actuator_preset("fixed_tilt_hexarotor"), 1.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace omnitraj
