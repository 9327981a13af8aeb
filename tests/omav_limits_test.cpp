// The OMAV's own limits (jerk, angular_acceleration, body_force, body_torque, body_force_cone,
// tilt): their state gradients and residual rows against central differences on random and
// edge-case states, their values against the trajectory's own flatness map, their parameter
// errors, and, on a built-in scenario, that each one binds: the plan without it exceeds the
// limit, the plan with it holds the limit (measured on dense samples of Trajectory::state,
// not by the term itself) and comes close to it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <string>

#include "plugins/builtins.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"
#include "penalties/body_wrench.hpp"
#include "penalties/penalty.hpp"
#include "verify/finite_difference.hpp"
#include "support/state_fields.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;
using testing::field;
using testing::zero_gradient;

struct Fixture {
  Fixture() {
    register_builtins();
    vehicle = paper_vehicle();
    vehicle.inertia << 0.06, 0.004, -0.002, 0.004, 0.07, 0.003, -0.002, 0.003, 0.1;  // not diagonal
    const PolytopeSpec b = box(Vec3(-1, -1, 0), Vec3(1, 1, 2));
    given = {*make_polytope(b.A, b.b).polytope};
    shrunk = {*shrink(given[0], 0.03).polytope};
  }
  std::unique_ptr<Penalty> make(const std::string& type, json params) {
    params["type"] = type;
    const PenaltyContext ctx{vehicle, 9.81, given, shrunk, 0.03};
    return penalties().create(type, Params(params, "test.json", "penalties[0]"), ctx);
  }
  RigidBody body() const { return RigidBody{vehicle.mass, vehicle.inertia, 9.81}; }
  Vehicle vehicle;
  std::vector<ConvexPolytope> given, shrunk;
};

SampleState random_state(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  SampleState s;
  s.p = Vec3(n(rng), n(rng), 1.0 + n(rng));
  s.v = Vec3(n(rng), n(rng), n(rng));
  s.a = Vec3(n(rng), n(rng), n(rng)) * 6.0;
  s.j = Vec3(n(rng), n(rng), n(rng)) * 4.0;
  s.q = Vec4(n(rng), n(rng), n(rng), n(rng)).normalized();
  s.R = Eigen::Quaterniond(s.q[0], s.q[1], s.q[2], s.q[3]).toRotationMatrix();
  s.omega = Vec3(n(rng), n(rng), n(rng)) * 2.0;
  s.omega_dot = Vec3(n(rng), n(rng), n(rng)) * 3.0;
  return s;
}


// Parameters that make each term active on about half of the random states.
struct LimitCase {
  const char* type;
  json params;
};
std::vector<LimitCase> cases() {
  return {{"jerk", {{"max", 6.0}}},
          {"angular_acceleration", {{"max", 4.0}}},
          {"body_force", {{"max", {14.0, 12.0, 30.0}}, {"min", {-10.0, -12.0, 5.0}}}},
          {"body_torque", {{"max", 0.3}}},
          {"body_force_cone", {{"half_angle", 0.6}}},
          {"body_force_cone", {{"half_angle", 1.2}, {"axis", {0.3, 0.0, 1.0}}}},
          {"tilt", {{"max", 0.5}}}};
}

class OmavLimit : public ::testing::TestWithParam<int> {
 protected:
  LimitCase c() const { return cases()[GetParam()]; }
};

std::string case_name(const ::testing::TestParamInfo<int>& info) {
  return cases()[info.param].type + std::to_string(info.param);
}

TEST_P(OmavLimit, GradientMatchesCentralDifferences) {
  Fixture fx;
  const LimitCase lc = c();
  auto term = fx.make(lc.type, lc.params);
  std::mt19937 rng(11 + GetParam());
  int active = 0;
  for (int trial = 0; trial < 60; ++trial) {
    SampleState s = random_state(rng, trial % 2 ? 1.0 : 0.5);
    StateGradient g = zero_gradient();
    const double scale = 0.7;
    const double f = term->evaluate(s, scale, g);
    ASSERT_GE(f, 0.0);
    if (f > 0.0) ++active;
    for (int k = 0; k < 27; ++k) {
      auto along = [&](double u) {
        SampleState t = s;
        field(t, k) = u;
        StateGradient unused = zero_gradient();
        return scale * term->evaluate(t, scale, unused);
      };
      const double fd = testing::five_point(along, field(s, k), 1e-4);
      EXPECT_LT(testing::relative_error(field(g, k), fd), 1e-6)
          << lc.type << " trial " << trial << " field " << k << ": " << field(g, k) << " vs " << fd;
    }
  }
  EXPECT_GT(active, 10) << "the test states should often violate the limit";
  EXPECT_LT(active, 60) << "... and sometimes not";
}

TEST_P(OmavLimit, ResidualRowsMatchCentralDifferences) {
  Fixture fx;
  const LimitCase lc = c();
  auto term = fx.make(lc.type, lc.params);
  const int m = term->residual_count(0);
  ASSERT_GT(m, 0);
  std::mt19937 rng(5 + GetParam());
  std::vector<double> r(m), rr(m);
  std::vector<StateGradient> rows(m);
  for (int trial = 0; trial < 30; ++trial) {
    SampleState s = random_state(rng, 1.0);
    for (auto& row : rows) row.setZero();
    term->residuals(s, r.data(), rows.data());
    // The residuals and the penalty agree on where the limit holds.
    const double worst = *std::max_element(r.begin(), r.end());
    StateGradient g = zero_gradient();
    EXPECT_EQ(term->evaluate(s, 1.0, g) > 0.0, worst > 0.0) << lc.type << " trial " << trial;
    EXPECT_EQ(term->violation(s) > 0.0, worst > 0.0) << lc.type << " trial " << trial;
    for (int i = 0; i < m; ++i) {
      for (int k = 0; k < 27; ++k) {
        auto along = [&](double u) {
          SampleState t = s;
          field(t, k) = u;
          term->residuals(t, rr.data(), nullptr);
          return rr[i];
        };
        const double fd = testing::five_point(along, field(s, k), 1e-5);
        EXPECT_LT(testing::relative_error(field(rows[i], k), fd), 1e-7)
            << lc.type << " residual " << i << " field " << k;
      }
    }
  }
}

TEST_P(OmavLimit, ZeroValueAndGradientWhereSatisfied) {
  Fixture fx;
  const LimitCase lc = c();
  auto term = fx.make(lc.type, lc.params);
  // Hover, level, at rest: inside every limit above.
  SampleState s;
  s.p = Vec3(0, 0, 1);
  s.v = Vec3::Zero();
  s.a = Vec3(0.2, -0.1, 0.0);
  s.j = Vec3(0.5, 0.0, 0.0);
  s.q = Vec4(1, 0, 0, 0);
  s.R = Mat3::Identity();
  s.omega = Vec3(0.1, 0.0, 0.2);
  s.omega_dot = Vec3(0.0, 0.3, 0.0);
  StateGradient g = zero_gradient();
  EXPECT_EQ(term->evaluate(s, 1.0, g), 0.0);
  double size = 0.0;
  for (int k = 0; k < 27; ++k) size += std::abs(field(g, k));
  EXPECT_EQ(size, 0.0);
  EXPECT_LT(term->violation(s), 0.0);
  EXPECT_GT(term->limit(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(All, OmavLimit, ::testing::Range(0, static_cast<int>(cases().size())),
                         case_name);

// ------------------------------------------------------------------ values and edge cases

// The terms' force and torque are the trajectory's own flatness map (what the file reports).
TEST(OmavLimits, ForceAndTorqueAreTheTrajectorysFlatnessMap) {
  register_builtins();
  ProblemSpec spec = open_space_problem();
  spec.vehicle.inertia << 0.06, 0.004, 0.0, 0.004, 0.07, 0.0, 0.0, 0.0, 0.1;
  Planner planner(spec);
  const Trajectory traj = planner.trajectory_of(planner.initial_guess());
  const RigidBody body{spec.vehicle.mass, spec.vehicle.inertia, spec.gravity};
  for (double t = 0.0; t <= traj.duration(); t += traj.duration() / 37) {
    const FlatState f = traj.state(t);
    const SampleState s = traj.sample(t);
    EXPECT_LT((body_force(body, s) - f.force).norm(), 1e-9 * (1.0 + f.force.norm())) << t;
    EXPECT_LT((body_torque(body, s) - f.torque).norm(), 1e-9 * (1.0 + f.torque.norm())) << t;
  }
}

TEST(OmavLimits, EdgeCases) {
  Fixture fx;
  SampleState s = random_state(*std::make_unique<std::mt19937>(2), 0.0);
  s.R.setIdentity();
  s.q = Vec4(1, 0, 0, 0);
  s.omega.setZero();
  s.omega_dot.setZero();
  StateGradient g = zero_gradient();

  // Free fall: zero force, which has no direction; the cone counts it as inside.
  s.a = Vec3(0, 0, -9.81);
  auto cone = fx.make("body_force_cone", {{"half_angle", 0.3}});
  EXPECT_EQ(cone->evaluate(s, 1.0, g), 0.0);
  EXPECT_NEAR(cone->violation(s), -0.3, 1e-12);
  double r = 0.0;
  StateGradient row = zero_gradient();
  cone->residuals(s, &r, &row);
  EXPECT_NEAR(r, 0.0, 1e-12);
  EXPECT_TRUE(std::isfinite(row.a.norm()) && std::isfinite(row.R.norm()));
  // Hover: the force is along body z, the angle is zero.
  s.a.setZero();
  EXPECT_NEAR(cone->violation(s), -0.3, 1e-12);
  // Rolled by 0.5 rad while hovering: the force is 0.5 rad off the body axis, 0.2 rad out.
  const double roll = 0.5;
  s.R = Eigen::AngleAxisd(roll, Vec3::UnitX()).toRotationMatrix();
  EXPECT_NEAR(cone->violation(s), 0.2, 1e-12);
  EXPECT_GT(cone->evaluate(s, 1.0, g), 0.0);

  // Tilt: the same roll is 0.5 rad of tilt; upside down is pi.
  auto tilt = fx.make("tilt", {{"max", 0.4}});
  EXPECT_NEAR(tilt->violation(s), 0.1, 1e-12);
  s.R = Eigen::AngleAxisd(M_PI, Vec3::UnitY()).toRotationMatrix();
  EXPECT_NEAR(tilt->violation(s), M_PI - 0.4, 1e-9);
  // A yaw is no tilt.
  s.R = Eigen::AngleAxisd(2.0, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(tilt->violation(s), -0.4, 1e-7);
  g = zero_gradient();
  EXPECT_EQ(tilt->evaluate(s, 1.0, g), 0.0);

  // Body force per axis at exactly the bound: satisfied, zero penalty; one newton over: 1 N.
  s.R.setIdentity();
  s.a = Vec3(7.0, 0.0, 0.0);  // f_b = (14, 0, 19.62)
  auto force = fx.make("body_force", {{"max", {14.0, 5.0, 30.0}}});
  g = zero_gradient();
  EXPECT_EQ(force->evaluate(s, 1.0, g), 0.0);
  EXPECT_NEAR(force->violation(s), 0.0, 1e-12);
  s.a.x() = 7.5;
  EXPECT_NEAR(force->violation(s), 1.0, 1e-12);
  EXPECT_NEAR(force->evaluate(s, 1.0, g), 1.0, 1e-12);
  // The lower bound: a body that cannot push down (min z = 0) in a fast descent.
  auto no_push_down = fx.make("body_force", {{"max", 40.0}, {"min", {-40.0, -40.0, 0.0}}});
  s.a = Vec3(0, 0, -11.81);  // f_b z = -4
  EXPECT_NEAR(no_push_down->violation(s), 4.0, 1e-12);
  EXPECT_NEAR(no_push_down->limit(), 20.0, 1e-12);  // half the tightest range

  // Torque: a pure spin about a principal axis needs none; spinning up about z needs J_zz.
  auto torque = fx.make("body_torque", {{"max", {1.0, 1.0, 0.05}}});
  const RigidBody body = fx.body();
  s.R.setIdentity();
  s.omega = Vec3(0, 0, 3.0);
  s.omega_dot = Vec3(0, 0, 1.0);
  const Vec3 tau = body_torque(body, s);
  const Vec3 expected = s.omega.cross(fx.vehicle.inertia * s.omega) + fx.vehicle.inertia * s.omega_dot;
  EXPECT_LT((tau - expected).norm(), 1e-12);
  EXPECT_NEAR(torque->violation(s), tau.z() - 0.05, 1e-12);
}

TEST(OmavLimits, ParameterErrorsNameTheField) {
  Fixture fx;
  auto message = [&](const std::string& type, json params) -> std::string {
    try {
      fx.make(type, params);
    } catch (const InputError& e) {
      return e.field() + ": " + e.problem();
    }
    return "no error";
  };
  EXPECT_EQ(message("jerk", json::object()), "penalties[0].max: is required");
  EXPECT_EQ(message("jerk", {{"max", -1.0}}), "penalties[0].max: must be > 0 (got -1)");
  EXPECT_EQ(message("angular_acceleration", {{"maxx", 1.0}}).substr(0, 35),
            "penalties[0].maxx: is not a known k");
  EXPECT_EQ(message("body_force", json::object()),
            "penalties[0].max: is required (a number or [x, y, z])");
  EXPECT_EQ(message("body_force", {{"max", {1.0, 2.0}}}),
            "penalties[0].max: must be an array of 3 numbers");
  EXPECT_EQ(message("body_force", {{"max", "big"}}),
            "penalties[0].max: must be a number or an array of 3 numbers");
  EXPECT_EQ(message("body_torque", {{"max", {1.0, 0.0, 1.0}}}),
            "penalties[0].max: must be > 0 on every axis when there is no \"min\" (got 0)");
  EXPECT_EQ(message("body_force", {{"max", 10.0}, {"min", {0.0, 0.0, 10.0}}}),
            "penalties[0].min: must be below max on every axis (axis 2: min 10, max 10)");
  EXPECT_EQ(message("body_force_cone", {{"half_angle", 3.5}}),
            "penalties[0].half_angle: must be an angle in (0, pi) rad (got 3.5)");
  EXPECT_EQ(message("body_force_cone", {{"half_angle", 0.5}, {"axis", {0, 0, 0}}}),
            "penalties[0].axis: must not be the zero vector");
  EXPECT_EQ(message("tilt", {{"max", 0.0}}),
            "penalties[0].max: must be an angle in (0, pi) rad (got 0)");
  EXPECT_EQ(message("tilt", {{"max", 0.5}}), "no error");
}

TEST(OmavLimits, Listed) {
  register_builtins();
  for (const char* name : {"jerk", "angular_acceleration", "body_force", "body_torque",
                           "body_force_cone", "tilt"})
    EXPECT_TRUE(penalties().contains(name)) << name;
}

// ------------------------------------------------------------------ binding in a scenario

// The quantity each limit bounds, from the trajectory's own flatness map.
using Measure = std::function<double(const FlatState&)>;

double worst_over(const Trajectory& traj, const Measure& m) {
  double worst = -1e300;
  const int n = static_cast<int>(std::ceil(traj.duration() / 0.01));
  for (int k = 0; k <= n; ++k) worst = std::max(worst, m(traj.state(std::min(traj.duration(), k * 0.01))));
  return worst;
}

struct Binding {
  const char* name;
  ProblemSpec spec;          // without the limit
  Measure measure;           // the bounded quantity (its limit is `fraction` of the free max)
  double fraction;
  std::function<TermSpec(double limit)> term;
};

TermSpec term_of(const char* type, double weight, json params) {
  TermSpec t;
  t.type = type;
  t.weight = weight;
  params["type"] = type;
  t.params = params;
  t.field = "penalties[4]";
  return t;
}

double cone_angle(const FlatState& f) { return std::atan2(f.force.head<2>().norm(), f.force.z()); }
double tilt_angle(const FlatState& f) { return std::acos(std::clamp(f.R(2, 2), -1.0, 1.0)); }
double lateral_force(const FlatState& f) { return f.force.head<2>().cwiseAbs().maxCoeff(); }

ProblemSpec fast_open_space() {
  ProblemSpec p = open_space_problem();
  p.penalties[0].params["max"] = 2.0;  // faster, so that the body limits matter
  p.penalties[1].params["max"] = 6.0;
  p.penalties[2].params["max"] = 1.5;
  return p;
}

std::vector<Binding> bindings() {
  return {
      {"jerk", fast_open_space(), [](const FlatState& f) { return f.jerk.norm(); }, 0.5,
       [](double L) { return term_of("jerk", 1e5, {{"max", L}}); }},
      {"angular_acceleration", fast_open_space(),
       [](const FlatState& f) { return f.angular_acceleration.norm(); }, 0.5,
       [](double L) { return term_of("angular_acceleration", 1e7, {{"max", L}}); }},
      {"body_torque", fast_open_space(),
       [](const FlatState& f) { return f.torque.cwiseAbs().maxCoeff(); }, 0.5,
       [](double L) { return term_of("body_torque", 1e10, {{"max", L}}); }},
      {"body_force", fast_open_space(), lateral_force, 0.5,
       [](double L) { return term_of("body_force", 1e3, {{"max", {L, L, 60.0}}}); }},
      {"body_force_cone", fast_open_space(), cone_angle, 0.5,
       [](double L) { return term_of("body_force_cone", 1e5, {{"half_angle", L}}); }},
      {"tilt", tilted_slot_problem(), tilt_angle, 0.85,
       [](double L) { return term_of("tilt", 1e6, {{"max", L}}); }},
  };
}

class OmavLimitBinds : public ::testing::TestWithParam<int> {};

TEST_P(OmavLimitBinds, InAScenario) {
  register_builtins();
  Binding b = bindings()[GetParam()];
  Planner free_planner(b.spec);
  const PlanResult free_plan = free_planner.plan();
  ASSERT_TRUE(free_plan.usable()) << b.name;
  const double free_max = worst_over(free_plan.trajectory, b.measure);
  const double L = b.fraction * free_max;

  ProblemSpec limited = b.spec;
  limited.penalties.push_back(b.term(L));
  Planner planner(limited);
  const PlanResult plan = planner.plan();
  std::string report;
  for (const auto& t : plan.check.terms)
    report += " " + t.type + " " + std::to_string(t.max_violation) + "/" + std::to_string(t.allowed);
  ASSERT_TRUE(plan.usable()) << b.name << ": " << plan.summary.message << report;
  EXPECT_TRUE(plan.check.ok) << b.name;
  const double limited_max = worst_over(plan.trajectory, b.measure);
  std::cout << "[binds] " << b.name << ": without the limit " << free_max << ", limit " << L
            << ", with it " << limited_max << " (duration " << free_plan.trajectory.duration()
            << " -> " << plan.trajectory.duration() << " s)\n";
  const double tolerance = limited.settings.check_limit_tolerance;
  EXPECT_LE(limited_max, L * (1.0 + tolerance)) << b.name;  // held (the dense check's tolerance)
  EXPECT_GE(limited_max, 0.85 * L) << b.name;               // and binding, not slack
  EXPECT_GT(free_max, L * (1.0 + tolerance)) << b.name;     // the free plan broke it
  // The term's own report agrees with the independent measure.
  EXPECT_EQ(plan.check.terms.back().type, b.name);
  EXPECT_LE(plan.check.terms.back().max_violation, plan.check.terms.back().allowed);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, OmavLimitBinds,
                         ::testing::Range(0, static_cast<int>(bindings().size())),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(bindings()[info.param].name);
                         });

}  // namespace
}  // namespace omnitraj
