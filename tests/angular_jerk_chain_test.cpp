// The core's chain rule through sigma''' (kNeedAngularJerk, the tilt_rate term): the penalty
// form's gradient and the constrained form's Jacobian against central differences, for every
// attitude map; and the planner's refusal of such a term with a map that does not give the
// angular jerk.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "forwarding_map.hpp"
#include "attitude/attitude_map.hpp"
#include "core/error.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "planner/planner.hpp"
#include "plugins/builtins.hpp"
#include "problem/constraint_problem.hpp"
#include "problem/scenarios.hpp"
#include "verify/finite_difference.hpp"

#include "support/dense_jacobian.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;

// The slot with the tilt-rotor preset and only the energy, the time and a tight tilt_rate
// (0.2 rad/s, so that the perturbed guess violates it), for attitude map `map`.
ProblemSpec tilt_rate_problem(const std::string& map, int order) {
  register_builtins();
  const ProblemSpec slot = slot_problem();
  json doc = problem_to_json(slot);
  doc["vehicle"]["actuators"] = "tilt_rotor_hexarotor";
  ProblemSpec spec = parse_problem(doc, "slot", "");
  spec.settings.attitude_map = map;
  spec.settings.order = order;
  spec.settings.samples_per_piece = 4;
  for (TermSpec& t : spec.penalties) t.enabled = false;
  spec.add_term("tilt_rate", 1.0).params["max"] = 0.2;
  return spec;
}

VecX perturbed_guess(Planner& planner, unsigned seed) {
  VecX x = planner.initial_guess();
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (int i = 0; i < x.size(); ++i) x[i] += noise(rng);
  return x;
}

class AngularJerkChain : public ::testing::TestWithParam<std::string> {};

TEST_P(AngularJerkChain, PenaltyFormGradientMatchesCentralDifferences) {
  for (int order : {3, 4}) {
    Planner planner(tilt_rate_problem(GetParam(), order));
    TrajectoryObjective& f = planner.objective();
    const VecX x = perturbed_guess(planner, 5);
    VecX g(x.size()), scratch(x.size());
    const double f0 = f.evaluate(x, g);
    ASSERT_GT(f.parts().terms.back(), 0.0) << "the tilt rate should be violated here";
    int resolved = 0;
    for (int i = 0; i < x.size(); ++i) {
      const double h = 1e-4 * std::max(1.0, std::abs(x[i]));
      auto along = [&](double v) {
        VecX y = x;
        y[i] = v;
        return f.evaluate(y, scratch);
      };
      const double fd = testing::five_point(along, x[i], h);
      // As objective_test: a few ulps of |f| per value through the stencil's weights.
      const double rounding = 6 * std::numeric_limits<double>::epsilon() * std::abs(f0) / h;
      const double scale = std::max({1.0, std::abs(fd), std::abs(g[i])});
      EXPECT_LT(std::abs(fd - g[i]), 1e-5 * scale + rounding)
          << GetParam() << " s = " << order << ", variable " << i << ": " << g[i] << " vs " << fd;
      if (rounding < 1e-4 * scale) ++resolved;
    }
    EXPECT_GE(resolved, 0.7 * x.size());
  }
}

TEST_P(AngularJerkChain, ConstrainedFormJacobianMatchesCentralDifferences) {
  Planner planner(tilt_rate_problem(GetParam(), 4));
  ConstraintProblem problem(planner.model());
  const int n = problem.dimension(), m = problem.constraint_count();
  ASSERT_GT(m, 0);
  const VecX x = perturbed_guess(planner, 7);
  VecX c0;
  MatX J;
  testing::dense_jacobian(problem, x, c0, J);
  ASSERT_GT(c0.maxCoeff(), 0.0) << "some tilt rate should exceed 0.2 rad/s here";
  for (int i = 0; i < n; ++i) {
    const double h = 1e-4 * std::max(1.0, std::abs(x[i]));
    const VecX fd = testing::difference_column(problem, x, i, h);
    for (int r = 0; r < m; ++r)
      ASSERT_LT(testing::relative_error(J(r, i), fd[r]), 1e-5)
          << GetParam() << " row " << r << " column " << i << ": " << J(r, i) << " vs " << fd[r];
  }
}

INSTANTIATE_TEST_SUITE_P(EveryMap, AngularJerkChain,
                         ::testing::Values("stereographic", "euler_zyx", "lie_algebra"),
                         [](const auto& info) { return info.param; });

// A map of a user's that gives no third order (ForwardingMap says only the second).
TEST(AngularJerk, AMapWithoutItIsRefusedForTheTermEvenDisabled) {
  register_builtins();
  if (!attitude_maps().contains("second_order_only"))
    attitude_maps().add(
        "second_order_only",
        [] { return std::make_unique<ForwardingMap>("second_order_only", "stereographic"); },
        "test");
  ProblemSpec spec = tilt_rate_problem("second_order_only", 4);
  try {
    Planner planner(spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("penalties["), std::string::npos) << m;
    EXPECT_NE(m.find("].type: the term 'tilt_rate' reads the angular jerk, which the attitude map "
                     "'second_order_only' does not give"),
              std::string::npos)
        << m;
  }
  spec.penalties.back().enabled = false;  // set_enabled could switch it on later
  EXPECT_THROW(Planner{spec}, InputError);
  spec.penalties.pop_back();  // without the term the map plans as any other
  for (TermSpec& t : spec.penalties) t.enabled = true;
  Planner planner(spec);
  EXPECT_NO_THROW(planner.plan());
}

}  // namespace
}  // namespace omnitraj
