// The whole objective evaluate(x, grad) against central differences, for every attitude map,
// at points where the terms are active (perturbed initial guesses of the scenario problems):
// once with all terms, once with each term alone.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "forwarding_map.hpp"
#include "attitude/attitude_map.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"
#include "verify/finite_difference.hpp"

namespace omnitraj {
namespace {

struct Case {
  const char* scenario;
  const char* map;
  int order;
  const char* inner_waypoints = "free";  // settings.inner_waypoints: "free" or "hull" (xi)
};

// only < 0: every term; else only term `only` (plus energy and time). The initial guess is
// perturbed and sped up step by step until the wanted terms are active (cubic penalties grow
// fast, and a needlessly huge cost only hides errors under rounding).
double worst_gradient_error(const Case& c, int only, double noise_sd) {
  ProblemSpec spec = scenario(c.scenario);
  spec.settings.attitude_map = c.map;
  spec.settings.order = c.order;
  spec.settings.samples_per_piece = 8;
  spec.settings.inner_waypoints = c.inner_waypoints;
  if (only >= 0)
    for (int k = 0; k < static_cast<int>(spec.penalties.size()); ++k)
      spec.penalties[k].enabled = (k == only);
  Planner planner(spec);
  TrajectoryObjective& f = planner.objective();
  const auto& L = planner.model().layout;
  // In open space the body is far from every wall: the corridor term cannot be activated.
  const bool corridor_reachable = std::string(c.scenario) != "open_space";
  auto wanted_active = [&](const CostParts& parts) {
    for (int k = 0; k < static_cast<int>(parts.terms.size()); ++k)
      if ((only < 0 || k == only) && !(k == 3 && !corridor_reachable) && parts.terms[k] <= 0.0)
        return false;
    return true;
  };
  VecX x, g(L.dimension), scratch(L.dimension);
  double f0 = 0.0;
  bool active = false;
  for (double speed_up = 0.0; speed_up <= 2.0 && !active; speed_up += 0.1) {
    x = planner.initial_guess();
    std::mt19937 rng(11 + only);
    std::normal_distribution<double> noise(0.0, noise_sd);
    for (int i = 0; i < x.size(); ++i) x[i] += noise(rng);
    for (int i = 0; i < L.pieces; ++i) x[L.tau_offset + i] -= speed_up;
    f0 = f.evaluate(x, g);
    active = wanted_active(f.parts());
  }
  EXPECT_TRUE(active) << "could not make the terms active";
  EXPECT_TRUE(std::isfinite(f0));
  f0 = f.evaluate(x, g);
  double worst = 0.0;
  int resolved = 0;  // variables where the rounding allowance is below 1e-4 relative
  int counted = 0;   // the variables that fraction is taken over
  for (int i = 0; i < x.size(); ++i) {
    const double h = 1e-4 * std::max(1.0, std::abs(x[i]));
    auto along = [&](double xi) {
      VecX y = x;
      y[i] = xi;
      return f.evaluate(y, scratch);
    };
    // One estimate: the five-point central difference (truncation O(h^4)) at h = 1e-4
    // relative. Its rounding: each value of f is off by a few ulps of |f| (f is large where
    // cubic penalties are active), and the stencil's weights sum to 18 / (12 h), so 4 ulps per
    // value allow 6 eps |f| / h on top of 1e-5 relative.
    const double fd = testing::five_point(along, x[i], h);
    const double rounding = 6 * std::numeric_limits<double>::epsilon() * std::abs(f0) / h;
    const double scale = std::max({1.0, std::abs(fd), std::abs(g[i])});
    const double tolerance = 1e-5 * scale + rounding;
    const double err = std::abs(fd - g[i]);
    EXPECT_LT(err, tolerance) << "variable " << i << ": analytic " << g[i] << " vs " << fd
                              << " (f = " << f0 << ", rounding allowance " << rounding << ")";
    worst = std::max(worst, err / scale);
    const bool attitude = i >= L.sigma_offset && i < L.tau_offset;
    if (attitude && !corridor_reachable) continue;  // see below
    ++counted;
    if (rounding < 1e-4 * scale) ++resolved;
  }
  // The rounding allowance must not swallow the check: for most entries a gradient error of
  // 1e-4 relative fails it. (In open space, sped up until the limits bind, |f| is about 1e11,
  // and the attitude joints' slopes, about 1e2, are all below its rounding: they are left out
  // of the count, and DirectionalDerivativesMatch covers them.)
  EXPECT_GE(resolved, 0.7 * counted) << resolved << " of " << counted << " resolved";
  return worst;
}

class ObjectiveGradient : public ::testing::TestWithParam<Case> {};

TEST_P(ObjectiveGradient, AllTermsMatchCentralDifferences) {
  RecordProperty("worst", std::to_string(worst_gradient_error(GetParam(), -1, 0.05)));
}

// Directional derivatives along random directions resolve the whole gradient even where the
// cost is huge (they are as large as |g|, far above the rounding floor).
TEST_P(ObjectiveGradient, DirectionalDerivativesMatch) {
  const Case c = GetParam();
  ProblemSpec spec = scenario(c.scenario);
  spec.settings.attitude_map = c.map;
  spec.settings.order = c.order;
  spec.settings.inner_waypoints = c.inner_waypoints;
  Planner planner(spec);
  TrajectoryObjective& f = planner.objective();
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  VecX x = planner.initial_guess();
  for (int i = 0; i < x.size(); ++i) x[i] += 0.2 * n01(rng);
  VecX g(x.size()), scratch(x.size());
  f.evaluate(x, g);
  for (int trial = 0; trial < 10; ++trial) {
    VecX d(x.size());
    for (int i = 0; i < d.size(); ++i) d[i] = n01(rng);
    d.normalize();
    auto along = [&](double u) { return f.evaluate(x + u * d, scratch); };
    const double fd = testing::five_point(along, 0.0, 1e-4);
    EXPECT_NEAR(g.dot(d), fd, 1e-6 * std::max(1.0, std::abs(fd))) << "direction " << trial;
  }
}

TEST_P(ObjectiveGradient, EachTermAloneMatchesCentralDifferences) {
  for (int term = 0; term < 4; ++term) {
    SCOPED_TRACE(::testing::Message() << "term " << term);
    worst_gradient_error(GetParam(), term, 0.1);
  }
}

// The culling (samples whose bound shows every attitude-reading term inactive skip the
// attitude map) changes no result: the same problem through a map that delegates to the
// stereographic one but offers no bound (so the angular-velocity limit never rules itself
// out and nothing is culled) gives the same value and
// gradient, at a point where the corridor and angular-velocity terms are active at some samples
// and culled at others.
TEST(ObjectiveCulling, SkippingTheAttitudeChangesNothing) {
  if (!attitude_maps().contains("test_unbounded_stereographic"))
    attitude_maps().add("test_unbounded_stereographic", [] {
      return std::make_unique<ForwardingMap>("test_unbounded_stereographic", "stereographic");
    }, "test");
  ProblemSpec spec = scenario("slot");
  Planner culled(spec);
  spec.settings.attitude_map = "test_unbounded_stereographic";
  Planner full(spec);
  const auto& L = culled.model().layout;
  int checked = 0;
  for (double speed_up : {0.0, 0.5, 1.0}) {
    VecX x = culled.initial_guess();
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.1);
    for (int i = 0; i < x.size(); ++i) x[i] += noise(rng);
    for (int i = 0; i < L.pieces; ++i) x[L.tau_offset + i] -= speed_up;
    VecX g1(L.dimension), g2(L.dimension);
    const double f1 = culled.objective().evaluate(x, g1);
    const double f2 = full.objective().evaluate(x, g2);
    const std::size_t skipped = culled.objective().samples_without_attitude();
    EXPECT_EQ(full.objective().samples_without_attitude(), 0u);
    EXPECT_NEAR(f1, f2, 1e-13 * std::abs(f2));
    EXPECT_LE((g1 - g2).norm(), 1e-12 * g2.norm()) << "speed-up " << speed_up;
    const auto& parts = culled.objective().parts();
    if (skipped > 0 && parts.terms[2] > 0.0 && parts.terms[3] > 0.0) ++checked;
  }
  EXPECT_GT(checked, 0) << "no point had both culled samples and active attitude terms";
}

// Terms switched on after the planner was built (Planner::set_enabled) are evaluated as if
// they had been on from the start: the objective must not keep what it saw at construction.
TEST(ObjectiveCulling, TermsEnabledLaterCount) {
  ProblemSpec spec = scenario("slot");
  Planner fresh(spec);
  for (TermSpec& t : spec.penalties)
    if (t.type == "corridor" || t.type == "angular_velocity") t.enabled = false;
  Planner later(spec);
  later.set_enabled("corridor", true);
  later.set_enabled("angular_velocity", true);
  const auto& L = fresh.model().layout;
  VecX x = fresh.initial_guess();
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (int i = 0; i < x.size(); ++i) x[i] += noise(rng);
  VecX g1(L.dimension), g2(L.dimension);
  const double f1 = fresh.objective().evaluate(x, g1);
  const double f2 = later.objective().evaluate(x, g2);
  EXPECT_GT(fresh.objective().parts().terms[3], 0.0);  // the corridor term is active here
  EXPECT_NEAR(f1, f2, 1e-13 * std::abs(f1));
  EXPECT_LE((g1 - g2).norm(), 1e-12 * g1.norm());
}

INSTANTIATE_TEST_SUITE_P(
    AllMaps, ObjectiveGradient,
    ::testing::Values(Case{"slot", "stereographic", 4}, Case{"slot", "euler_zyx", 4},
                      Case{"slot", "lie_algebra", 4}, Case{"tilted_slot", "stereographic", 3},
                      Case{"open_space", "lie_algebra", 3}, Case{"open_space", "euler_zyx", 2},
                      // The paper's joints inside a polytope: convex weights xi (the hull map).
                      Case{"slot", "stereographic", 4, "hull"},
                      Case{"open_space", "lie_algebra", 3, "hull"}),
    [](const auto& info) {
      return std::string(info.param.scenario) + "_" + info.param.map + "_s" +
             std::to_string(info.param.order) + "_" + info.param.inner_waypoints;
    });

}  // namespace
}  // namespace omnitraj
