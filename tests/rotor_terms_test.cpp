// The rotor terms rotor_thrust and tilt_angle (penalties/rotor_limits): their state gradients
// and residual rows against central differences on both presets where the limits are
// violated, their values against hover worked out by hand and against Allocation::allocate,
// their refusals, and that evaluating them allocates nothing (alone and in the objective, there
// with tilt_rate too, whose own checks are in tilt_rate_test.cpp).
// This binary counts allocations (support/allocation_counter.hpp, included once, here).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "penalties/body_wrench.hpp"
#include "penalties/penalty.hpp"
#include "penalties/rotor_limits.hpp"
#include "planner/planner.hpp"
#include "plugins/builtins.hpp"
#include "problem/scenarios.hpp"
#include "state/actuators.hpp"
#include "verify/finite_difference.hpp"
#include "verify/gradient_checker.hpp"

#include "support/allocation_counter.hpp"
#include "support/rotor_fixture.hpp"
#include "support/state_fields.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;
using testing::field;
using testing::zero_gradient;

constexpr double kPi = 3.14159265358979323846;

using Fixture = testing::RotorFixture;

SampleState random_state(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  SampleState s;
  s.p = Vec3(n(rng), n(rng), 1.0 + n(rng));
  s.v = Vec3(n(rng), n(rng), n(rng));
  s.a = Vec3(n(rng), n(rng), n(rng)) * 5.0;
  s.j = Vec3(n(rng), n(rng), n(rng));
  s.q = Vec4(n(rng), n(rng), n(rng), n(rng)).normalized();
  s.R = Eigen::Quaterniond(s.q[0], s.q[1], s.q[2], s.q[3]).toRotationMatrix();
  s.omega = Vec3(n(rng), n(rng), n(rng)) * 2.0;
  s.omega_dot = Vec3(n(rng), n(rng), n(rng)) * 3.0;
  return s;
}

// Near a level hover, where the presets' thrusts and tilts are moderate (the fixed-tilt preset
// hovers only within ~16 deg of level).
SampleState near_hover(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  SampleState s = random_state(rng, 1.0);
  s.a = 0.5 * Vec3(n(rng), n(rng), n(rng));
  s.q = Vec4(1.0, 0.05 * n(rng), 0.05 * n(rng), 0.05 * n(rng)).normalized();
  s.R = Eigen::Quaterniond(s.q[0], s.q[1], s.q[2], s.q[3]).toRotationMatrix();
  s.omega = 0.2 * Vec3(n(rng), n(rng), n(rng));
  s.omega_dot = 0.5 * Vec3(n(rng), n(rng), n(rng));
  return s;
}

// Either, by trial: one in three near hover.
SampleState test_state(std::mt19937& rng, int trial) {
  if (trial % 3 == 0) return near_hover(rng);
  return random_state(rng, trial % 3 == 1 ? 1.0 : 0.5);
}

// Level hover: a = 0, R = I, no rotation.
SampleState hover() {
  SampleState s;
  s.p = Vec3(0, 0, 1);
  s.v = s.a = s.j = Vec3::Zero();
  s.q = Vec4(1, 0, 0, 0);
  s.R = Mat3::Identity();
  s.omega = s.omega_dot = Vec3::Zero();
  return s;
}


// A term on a preset whose rotors' bounds are changed so that random states often violate
// them: f_max lowered (and, for a tilt-rotor, whose thrusts are >= 0, f_min raised) or tilt
// ranges narrowed per rotor, or overridden by the term's "min"/"max".
struct RotorCase {
  const char* name;
  const char* type;
  const char* preset;
  json params;
  double f_min, f_max;   // every rotor's thrust range
  bool own_tilt_ranges;  // rotor i's tilt range [-0.3 - 0.1 i, 0.4 + 0.05 i]
};
std::vector<RotorCase> cases() {
  return {
      {"thrust_fixed", "rotor_thrust", "fixed_tilt_hexarotor", json::object(), 0.0, 6.0, false},
      {"thrust_fixed_raised_min", "rotor_thrust", "fixed_tilt_hexarotor", json::object(), 1.5,
       9.0, false},
      {"thrust_tilt", "rotor_thrust", "tilt_rotor_hexarotor", json::object(), 2.0, 5.0, false},
      {"tilt_override", "tilt_angle", "tilt_rotor_hexarotor", {{"min", -0.4}, {"max", 0.6}}, 0.0,
       15.0, false},
      {"tilt_own_ranges", "tilt_angle", "tilt_rotor_hexarotor", json::object(), 0.0, 15.0, true},
      {"tilt_off_centre", "tilt_angle", "tilt_rotor_hexarotor", {{"min", -0.2}, {"max", 2.5}}, 0.0,
       15.0, false},
  };
}

Fixture fixture_for(const RotorCase& c) {
  Fixture fx(c.preset, /*skew=*/true);
  for (std::size_t i = 0; i < fx.vehicle.actuators.rotors.size(); ++i) {
    Rotor& r = fx.vehicle.actuators.rotors[i];
    r.f_min = c.f_min;
    r.f_max = c.f_max;
    if (c.own_tilt_ranges) r.tilt_min = -0.3 - 0.1 * i, r.tilt_max = 0.4 + 0.05 * i;
  }
  return fx;
}

// Where a tilt-rotor's thrust nears zero its tilt turns as 1/T and differences cannot follow:
// such states are left out (the allocation takes those gradients as 0 at T = 0).
bool near_zero_thrust(const Fixture& fx, const SampleState& s) {
  if (!fx.vehicle.actuators.rotors[0].tilting) return false;
  const RotorCommands c = fx.allocate(s);
  return *std::min_element(c.thrust.begin(), c.thrust.end()) < 0.3;
}

// Central differences of a term's penalty along state field k. A stencil across a rotor's
// bound (some residual changing sign: that rotor's cubic has a jump in its third derivative,
// whether or not the others keep f > 0) has an error of order h^2: a step 100 times smaller
// is used there.
double penalty_difference(const Penalty& term, const SampleState& s, int k) {
  const int m = term.residual_count(0);
  std::vector<double> r(m);
  auto signs = [&](const SampleState& t) {
    term.residuals(t, r.data(), nullptr);
    std::vector<bool> out(m);
    for (int i = 0; i < m; ++i) out[i] = r[i] > 0.0;
    return out;
  };
  auto along = [&](double u) {
    SampleState t = s;
    field(t, k) = u;
    StateGradient unused = zero_gradient();
    return term.evaluate(t, 1.0, unused);
  };
  SampleState copy = s;
  const double h = 1e-4, x = field(copy, k);
  const std::vector<bool> here = signs(s);
  for (double u : {x - 2 * h, x + 2 * h}) {
    SampleState t = s;
    field(t, k) = u;
    if (signs(t) != here) return testing::five_point(along, x, h / 100);
  }
  return testing::five_point(along, x, h);
}

class RotorTerm : public ::testing::TestWithParam<int> {
 protected:
  RotorCase c() const { return cases()[GetParam()]; }
};

std::string case_name(const ::testing::TestParamInfo<int>& info) {
  return cases()[info.param].name;
}

TEST_P(RotorTerm, GradientMatchesCentralDifferences) {
  const RotorCase rc = c();
  const Fixture fx = fixture_for(rc);
  auto term = fx.make(rc.type, rc.params);
  std::mt19937 rng(21 + GetParam());
  int active = 0, tried = 0;
  for (int trial = 0; trial < 80; ++trial) {
    SampleState s = test_state(rng, trial);
    if (near_zero_thrust(fx, s)) continue;
    ++tried;
    StateGradient g = zero_gradient();
    const double scale = 0.7;
    const double f = term->evaluate(s, scale, g);
    ASSERT_GE(f, 0.0);
    if (f > 0.0) ++active;
    for (int k = 0; k < 27; ++k) {
      const double fd = scale * penalty_difference(*term, s, k);
      EXPECT_LT(testing::relative_error(field(g, k), fd), 1e-6)
          << rc.name << " trial " << trial << " field " << k << ": " << field(g, k) << " vs "
          << fd;
    }
  }
  EXPECT_GT(tried, 50) << "too many states near zero thrust";
  EXPECT_GT(active, tried / 4) << "the test states should often violate the limits";
  EXPECT_LT(active, tried) << "... and sometimes not";
}

TEST_P(RotorTerm, ResidualRowsMatchCentralDifferences) {
  const RotorCase rc = c();
  const Fixture fx = fixture_for(rc);
  auto term = fx.make(rc.type, rc.params);
  const int m = term->residual_count(0);
  ASSERT_EQ(m, 12);  // 2 per rotor
  std::mt19937 rng(41 + GetParam());
  int positive = 0, tried = 0;
  for (int trial = 0; trial < 30; ++trial) {
    SampleState s = test_state(rng, trial);
    if (near_zero_thrust(fx, s)) continue;
    ++tried;
    std::vector<double> r(m);
    std::vector<StateGradient> rows(m, zero_gradient());
    term->residuals(s, r.data(), rows.data());
    // The penalty is the sum of the cubed positive parts; the worst residual the violation.
    StateGradient unused = zero_gradient();
    double cubes = 0.0;
    for (double v : r) cubes += std::pow(std::max(v, 0.0), 3);
    EXPECT_NEAR(term->evaluate(s, 1.0, unused), cubes, 1e-10 * std::max(1.0, cubes));
    EXPECT_NEAR(term->violation(s), *std::max_element(r.begin(), r.end()), 1e-12);
    positive += *std::max_element(r.begin(), r.end()) > 0.0;
    std::vector<double> r2(m);
    term->residuals(s, r2.data(), nullptr);
    EXPECT_EQ(r, r2) << "residuals without rows";
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < 27; ++k) {
        auto along = [&](double u) {
          SampleState t = s;
          field(t, k) = u;
          std::vector<double> rr(m);
          term->residuals(t, rr.data(), nullptr);
          return rr[i];
        };
        const double fd = testing::five_point(along, field(s, k), 1e-4);
        EXPECT_LT(testing::relative_error(field(rows[i], k), fd), 1e-7)
            << rc.name << " trial " << trial << " residual " << i << " field " << k;
      }
  }
  EXPECT_GT(tried, 15);
  EXPECT_GT(positive, 3);
}

// The verifier (verify/gradient_checker.hpp) on random flat points through an attitude map:
// the gradient through the map, the residual rows, and the rest of the contract (f >= 0,
// gradient added, only declared fields read, penalty and residuals agreeing).
TEST_P(RotorTerm, PassesTheGradientChecker) {
  const RotorCase rc = c();
  const Fixture fx = fixture_for(rc);
  auto term = fx.make(rc.type, rc.params);
  const auto map = attitude_maps().create("stereographic");
  testing::FlatPoint centre;
  centre.p = Vec3(0.0, 0.0, 1.0);
  std::vector<testing::FlatPoint> points;
  for (const auto& x : testing::random_points({centre}, *map, 120, 3 + GetParam()))
    if (!near_zero_thrust(fx, testing::state_at(x, *map))) points.push_back(x);
  ASSERT_GT(points.size(), 40u);
  const testing::TermCheck check = testing::check_term(rc.type, *term, *map, points);
  EXPECT_TRUE(check.ok()) << check.describe();
  EXPECT_GT(check.active, 10) << check.describe();
}

INSTANTIATE_TEST_SUITE_P(Presets, RotorTerm, ::testing::Range(0, 6), case_name);

// The level hover of the 2 kg vehicle on the fixed-tilt preset: every rotor tilted 30 deg
// about its arm, equal thrusts whose lateral forces and yaw torques cancel, so
// 6 T cos 30 deg = m g. With the 6 x 6 allocation invertible, that is the allocation.
TEST(RotorThrust, HoverOnTheFixedTiltPresetByHand) {
  Fixture fx("fixed_tilt_hexarotor");
  const double T = 2.0 * 9.81 / (6.0 * std::cos(kPi / 6));  // 3.776 N
  ASSERT_NEAR(T, 3.776, 1e-3);
  const SampleState s = hover();
  for (Rotor& r : fx.vehicle.actuators.rotors) r.f_max = 3.5;
  auto low = fx.make("rotor_thrust", json::object());
  const auto& rotor_limit = dynamic_cast<const RotorLimit&>(*low);
  for (int i = 0; i < rotor_limit.rotors(); ++i)
    EXPECT_NEAR(rotor_limit.value(s, i), T, 1e-12) << "rotor " << i;
  StateGradient g = zero_gradient();
  EXPECT_NEAR(low->evaluate(s, 1.0, g), 6.0 * std::pow(T - 3.5, 3), 1e-12);
  EXPECT_NEAR(low->violation(s), T - 3.5, 1e-12);
  EXPECT_EQ(low->unit(), "N");
  EXPECT_DOUBLE_EQ(low->limit(), 3.5);  // f_max - f_min
  // Every T = m (g + a_z) / (6 cos 30 deg) at level, so df/da_z = 18 (T - 3.5)^2 T / g; a
  // lateral a moves the thrusts by amounts summing to 0 (the 120 deg symmetry of the layout).
  EXPECT_NEAR(g.a.z(), 18.0 * std::pow(T - 3.5, 2) * T / 9.81, 1e-10);
  EXPECT_NEAR(g.a.head<2>().norm(), 0.0, 1e-12);

  for (Rotor& r : fx.vehicle.actuators.rotors) r.f_max = 15.0;
  auto high = fx.make("rotor_thrust", json::object());
  g = zero_gradient();
  EXPECT_EQ(high->evaluate(s, 1.0, g), 0.0);
  EXPECT_EQ(g.a.norm() + g.R.norm() + g.omega.norm() + g.omega_dot.norm(), 0.0);
  EXPECT_LT(high->violation(s), 0.0);
  EXPECT_NEAR(high->violation(s), -T, 1e-12);  // the nearer bound is f_min = 0
  EXPECT_DOUBLE_EQ(high->limit(), 15.0);
}

// The tilt-rotor preset under a pure body force f: u_i = f_z / 6, v_i = f . (e_i x z) / 3
// (state/actuators.hpp). With f = m (a_x, 0, g), e_i x z = (sin psi_i, -cos psi_i, 0):
// alpha_i = atan2(2 a_x sin psi_i, g), T_i = (m / 6) |(g, 2 a_x sin psi_i)|.
TEST(TiltAngle, LateralAccelerationOnTheTiltRotorPresetByHand) {
  Fixture fx("tilt_rotor_hexarotor");
  SampleState s = hover();
  const double ax = 3.0, g = 9.81;
  s.a = Vec3(ax, 0, 0);
  auto tilt = fx.make("tilt_angle", {{"min", -0.3}, {"max", 0.3}});
  auto thrust = fx.make("rotor_thrust", json::object());
  const auto& tilts = dynamic_cast<const RotorLimit&>(*tilt);
  const auto& thrusts = dynamic_cast<const RotorLimit&>(*thrust);
  double expected = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double lateral = 2.0 * ax * std::sin(i * kPi / 3);
    const double alpha = std::atan2(lateral, g);
    EXPECT_NEAR(tilts.value(s, i), alpha, 1e-12) << "rotor " << i;
    EXPECT_NEAR(thrusts.value(s, i), 2.0 / 6.0 * std::hypot(g, lateral), 1e-12) << "rotor " << i;
    expected += std::pow(std::max(std::abs(alpha) - 0.3, 0.0), 3);
  }
  const double worst = std::atan2(2.0 * ax * std::sin(kPi / 3), g);  // 0.487 rad, rotors 1, 2, 4, 5
  EXPECT_NEAR(expected, 4.0 * std::pow(worst - 0.3, 3), 1e-15);
  StateGradient grad = zero_gradient();
  EXPECT_NEAR(tilt->evaluate(s, 1.0, grad), expected, 1e-12);
  EXPECT_NEAR(tilt->violation(s), worst - 0.3, 1e-12);
  EXPECT_EQ(tilt->unit(), "rad");
  EXPECT_DOUBLE_EQ(tilt->limit(), 0.3);  // half the range
  // Rotors 1, 2 tilt to +0.487, rotors 4, 5 to -0.487, each with |d alpha / d a_x| =
  // 2 sin 60 deg g / (g^2 + (2 a_x sin 60 deg)^2).
  EXPECT_NEAR(grad.a.x(), 4.0 * 3.0 * std::pow(worst - 0.3, 2) * (2.0 * std::sin(kPi / 3) * g) /
                              (g * g + std::pow(2.0 * ax * std::sin(kPi / 3), 2)),
              1e-10);
  // The presets' own range is the full turn [-pi, pi]: never violated.
  auto own = fx.make("tilt_angle", json::object());
  EXPECT_EQ(own->evaluate(s, 1.0, grad), 0.0);
  EXPECT_NEAR(own->violation(s), worst - kPi, 1e-12);
  EXPECT_DOUBLE_EQ(own->limit(), kPi);
}

// The terms see the thrusts and tilts Allocation::allocate gives, at random states (the tilt
// on the turn centred on the range: with the full range that is atan2's own).
TEST(RotorTerms, AgreeWithTheAllocation) {
  for (const char* preset : {"fixed_tilt_hexarotor", "tilt_rotor_hexarotor"}) {
    SCOPED_TRACE(preset);
    Fixture fx(preset, true);
    auto thrust = fx.make("rotor_thrust", json::object());
    const auto& thrusts = dynamic_cast<const RotorLimit&>(*thrust);
    std::mt19937 rng(9);
    for (int trial = 0; trial < 20; ++trial) {
      const SampleState s = random_state(rng, 1.0);
      const RotorCommands c = fx.allocate(s);
      for (int i = 0; i < 6; ++i)
        EXPECT_NEAR(thrusts.value(s, i), c.thrust[i], 1e-12 * (1.0 + std::abs(c.thrust[i])));
      if (c.tilt.empty()) continue;
      auto tilt = fx.make("tilt_angle", json::object());
      auto narrow = fx.make("tilt_angle", {{"min", 0.5}, {"max", 1.5}});
      for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(dynamic_cast<const RotorLimit&>(*tilt).value(s, i), c.tilt[i], 1e-12);
        // Off centre: the same direction, within pi of the range's midpoint 1.
        const double a = dynamic_cast<const RotorLimit&>(*narrow).value(s, i);
        EXPECT_NEAR(std::remainder(a - c.tilt[i], 2 * kPi), 0.0, 1e-12);
        EXPECT_GT(a, 1.0 - kPi);
        EXPECT_LE(a, 1.0 + kPi);
      }
    }
  }
}

// The tilt's excess is the angle to the nearer end of the range, so the penalty is continuous
// where the angle wraps, opposite the range's midpoint c (both ends are pi - half range away).
// Rotor 0 (arm +x, tilting about x) under a pure body force: u_0 = f_z / 6, v_0 = -f_y / 3, so
// f = k (0, -3 sin theta, 6 cos theta) turns it to theta; theta = c + pi -+ 1e-7 straddles the
// wrap.
TEST(TiltAngle, ContinuousWhereTheAngleWraps) {
  Fixture fx("tilt_rotor_hexarotor");
  for (const auto& range : {std::pair<double, double>{-0.5, 0.5}, {0.3, 2.5}}) {
    const double c = 0.5 * (range.first + range.second), half = 0.5 * (range.second - range.first);
    SCOPED_TRACE("centre " + std::to_string(c));
    auto term = fx.make("tilt_angle", {{"min", range.first}, {"max", range.second}});
    const auto& rl = dynamic_cast<const RotorLimit&>(*term);
    double values[2], rotor0[2];
    for (int side = 0; side < 2; ++side) {
      const double theta = c + kPi + (side ? 1e-7 : -1e-7);
      SampleState s = hover();
      s.a = Vec3(0.0, -3.0 * std::sin(theta), 6.0 * std::cos(theta)) * 5.0 / 2.0 -
            Vec3(0, 0, 9.81);  // f / m - g with k = 5 N, m = 2 kg
      StateGradient g = zero_gradient();
      values[side] = term->evaluate(s, 1.0, g);
      rotor0[side] = rl.value(s, 0);
      // Rotor 0's excess is pi - half range on both sides, up to the 1e-7 step.
      EXPECT_NEAR(std::max(rotor0[side] - range.second, range.first - rotor0[side]), kPi - half,
                  2e-7);
    }
    EXPECT_NEAR(rotor0[1] - rotor0[0], -2 * kPi, 1e-6);  // the value jumps by the full turn
    EXPECT_NEAR(values[0], values[1], 1e-5 * values[0]);  // the penalty does not
  }
}

// --- Refusals -------------------------------------------------------------------------------

std::string error_of(const Fixture& fx, const std::string& type, json params) {
  try {
    fx.make(type, std::move(params));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// A NaN in the state is never "inside" the limits.
TEST(RotorTerms, ANotANumberStateIsNeverWithinTheLimits) {
  for (const char* preset : {"fixed_tilt_hexarotor", "tilt_rotor_hexarotor"}) {
    const Fixture fx(preset);
    SampleState s = hover();
    s.a.x() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(std::isnan(fx.make("rotor_thrust", json::object())->violation(s))) << preset;
  }
  const Fixture fx("tilt_rotor_hexarotor");
  SampleState s = hover();
  s.omega_dot.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(fx.make("tilt_angle", json::object())->violation(s)));
}

TEST(RotorTerms, RefuseAVehicleWithoutActuators) {
  const Fixture fx("");
  for (const char* type : {"rotor_thrust", "tilt_angle"}) {
    EXPECT_EQ(error_of(fx, type, json::object()),
              std::string("test.json: penalties[0].type: ") + type +
                  " needs vehicle.actuators (a preset or rotors; docs/file-formats.md)");
  }
}

TEST(TiltAngle, RefusesFixedTiltRotors) {
  const Fixture fx("fixed_tilt_hexarotor");
  const std::string e = error_of(fx, "tilt_angle", json::object());
  EXPECT_NE(e.find("penalties[0].type: tilt_angle needs tilting rotors"), std::string::npos) << e;
  EXPECT_NE(e.find("fixed_tilt_hexarotor"), std::string::npos) << e;
  EXPECT_NE(e.find("fixed-tilt"), std::string::npos) << e;
  // Made directly, the term refuses them too.
  EXPECT_THROW((void)RotorLimit(RotorQuantity::tilt, fx.body(), fx.vehicle.actuators),
               std::invalid_argument);
}

TEST(RotorTerms, ParameterErrors) {
  const Fixture fx("tilt_rotor_hexarotor");
  auto has = [&](const char* type, json params, const std::string& text) {
    const std::string e = error_of(fx, type, std::move(params));
    EXPECT_NE(e.find(text), std::string::npos) << type << ": " << e;
  };
  has("rotor_thrust", {{"max", 10.0}}, "penalties[0].max: is not a known key");
  has("rotor_thrust", {{"weight", 2.0}, {"enabled", true}}, "(no error)");  // the generic keys
  has("tilt_angle", {{"maxx", 1.0}}, "penalties[0].maxx: is not a known key");
  has("tilt_angle", {{"max", 4.0}}, "penalties[0].max: must be an angle in [-pi, pi] rad (got 4)");
  has("tilt_angle", {{"min", "low"}}, "penalties[0].min: must be a number");
  has("tilt_angle", {{"min", 0.5}, {"max", 0.2}},
      "penalties[0].min: leaves no tilt range on rotor 0: min 0.5 is not below max 0.2");
  has("tilt_angle", {{"max", -3.5}}, "must be an angle");
  has("tilt_angle", {{"max", -kPi}}, "leaves no tilt range");  // min is the rotors' -pi
  has("tilt_angle", {{"min", -1.0}}, "(no error)");
}

// Actuators the allocation refuses are the term's error, with the field's path.
TEST(RotorTerms, BadActuatorsAreTheTermsError) {
  Fixture fx("fixed_tilt_hexarotor");
  fx.vehicle.actuators.rotors[2].f_max = 0.0;
  const std::string e = error_of(fx, "rotor_thrust", json::object());
  EXPECT_NE(e.find("penalties[0].type: rotor_thrust: vehicle.actuators.rotors[2].f_max: not above "
                   "f_min"),
            std::string::npos)
      << e;
  Fixture tilting("tilt_rotor_hexarotor");
  tilting.vehicle.actuators.rotors[4].tilt_min = tilting.vehicle.actuators.rotors[4].tilt_max = 0.2;
  const std::string t = error_of(tilting, "tilt_angle", json::object());
  EXPECT_NE(t.find("tilt_angle: vehicle.actuators.rotors[4].tilt_max: not above tilt_min"),
            std::string::npos)
      << t;
}

TEST(RotorTerms, NeedTheWholeAttitudeState) {
  const Fixture fx("tilt_rotor_hexarotor");
  for (const char* type : {"rotor_thrust", "tilt_angle"})
    EXPECT_EQ(fx.make(type, json::object())->needs(),
              unsigned(kNeedAttitude | kNeedAngularVelocity | kNeedAngularAcceleration))
        << type;
}

// --- No allocation ----------------------------------------------------------------------------

struct Counts {
  long news, mallocs;
};
Counts now() { return {g_news.load(), g_mallocs.load()}; }

// The counters see what they must: a new expression and an Eigen vector.
TEST(RotorTermAllocations, CountersSeeAllocations) {
#ifndef OMNITRAJ_COUNTS_NEW
  GTEST_SKIP() << "allocation counting needs a build without sanitizers";
#endif
  const Counts before = now();
  auto* p = new std::vector<int>(100);
  EXPECT_GT(now().news, before.news);
  delete p;
#ifdef OMNITRAJ_COUNTS_MALLOC
  const long m = now().mallocs;
  VecX v = VecX::Random(64);
  EXPECT_GT(now().mallocs, m);
  EXPECT_TRUE(v.allFinite());
#endif
}

TEST(RotorTermAllocations, EvaluateViolationAndResidualsAllocateNothing) {
#ifndef OMNITRAJ_COUNTS_NEW
  GTEST_SKIP() << "allocation counting needs a build without sanitizers";
#endif
  for (int k = 0; k < static_cast<int>(cases().size()); ++k) {
    const RotorCase rc = cases()[k];
    SCOPED_TRACE(rc.name);
    const Fixture fx = fixture_for(rc);
    auto term = fx.make(rc.type, rc.params);
    std::mt19937 rng(5);
    std::vector<SampleState> states;
    for (int i = 0; i < 20; ++i) states.push_back(random_state(rng, 1.0));
    const int m = term->residual_count(0);
    std::vector<double> r(m);
    std::vector<StateGradient> rows(m, zero_gradient());
    double sum = 0.0;
    int active = 0;
    const Counts before = now();
    for (const SampleState& s : states) {
      StateGradient g = zero_gradient();
      const double f = term->evaluate(s, 0.5, g);
      active += f > 0.0;
      sum += f + term->violation(s) + g.R.norm();
      term->residuals(s, r.data(), rows.data());
      term->residuals(s, r.data(), nullptr);
      sum += r[0];
    }
    const Counts after = now();
    EXPECT_TRUE(std::isfinite(sum));
    EXPECT_GT(active, 2);
    EXPECT_EQ(after.news - before.news, 0) << "operator new calls";
    EXPECT_EQ(after.mallocs - before.mallocs, 0) << "malloc calls";
  }
}

// In the objective too, both terms and tilt_rate active (tests/objective_alloc_test.cpp's slot has no
// actuators, so it cannot hold them).
TEST(RotorTermAllocations, ObjectiveWithTheTermsAllocatesNothing) {
#ifndef OMNITRAJ_COUNTS_NEW
  GTEST_SKIP() << "allocation counting needs a build without sanitizers";
#endif
  register_builtins();
  for (int threads : {1, 2}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    ProblemSpec spec = slot_problem();
    spec.settings.threads = threads;
    spec.vehicle.actuators = tilt_rotor_hexarotor();
    for (Rotor& r : spec.vehicle.actuators.rotors) r.f_max = 3.4;  // hover needs 3.27 N
    spec.add_term("rotor_thrust", 1e3);
    spec.add_term("tilt_angle", 1e3, {{"min", -0.05}, {"max", 0.05}});
    spec.add_term("tilt_rate", 1e3, {{"max", 0.05}});  // the third-order attitude path too
    Planner planner(spec);
    TrajectoryObjective& f = planner.objective();
    std::vector<VecX> points;
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.05);
    for (int k = 0; k < 3; ++k) {
      VecX x = planner.initial_guess();
      if (k > 0)
        for (int i = 0; i < x.size(); ++i) x[i] += noise(rng);
      points.push_back(x);
    }
    VecX g(f.dimension());
    f.evaluate(points[0], g);  // the warm-up
    const auto& parts = f.parts().terms;
    ASSERT_EQ(parts.size(), spec.penalties.size());
    EXPECT_GT(parts[parts.size() - 3], 0.0) << "rotor_thrust inactive";
    EXPECT_GT(parts[parts.size() - 2], 0.0) << "tilt_angle inactive";
    EXPECT_GT(parts[parts.size() - 1], 0.0) << "tilt_rate inactive";
    double sum = 0.0;
    const Counts before = now();
    for (int repeat = 0; repeat < 2; ++repeat)
      for (const VecX& x : points) sum += f.evaluate(x, g);
    const Counts after = now();
    EXPECT_TRUE(std::isfinite(sum));
    EXPECT_EQ(after.news - before.news, 0) << "operator new calls in 6 evaluations";
    EXPECT_EQ(after.mallocs - before.mallocs, 0) << "malloc calls in 6 evaluations";
  }
}

}  // namespace
}  // namespace omnitraj
