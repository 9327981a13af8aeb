// The feasibility target on the default hard suite (`omnitraj suite`, seed 1, 60 problems):
// with each attitude map and the default settings (feasibility loop on, lbfgs), at least 99 %
// of the problems are verified by the planner's dense check AND by the independent check of
// verify/independent_check.hpp on the trajectory as written, and no run the planner calls
// verified is rejected by the independent check. The table of what failed is printed, by
// family, so a regression says where it is.
//
// The clock is taken out: time_limit and feasibility_time are lifted, so that a slow or busy
// machine gets the same result (no solve of the suite comes near the 10 s default in a
// Release build). In the sanitized build (about 10 times slower, and clang's rounding takes
// some solves into other basins) every fifth problem runs and only the claim is asserted: no
// run verified that the independent check rejects.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "bench/hard_suite.hpp"
#include "io/trajectory_writer.hpp"
#include "planner/planner.hpp"
#include "plugins/builtins.hpp"
#include "verify/independent_check.hpp"

namespace omnitraj {
namespace {

const std::vector<SuiteProblem>& default_suite() {
  static const std::vector<SuiteProblem> suite = make_hard_suite(suite_families(), 1, 60);
  return suite;
}

class SuiteVerified : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { register_builtins(); }
};

TEST_P(SuiteVerified, AtLeast99PercentVerifiedAndNoFalseClaim) {
  const std::string map = GetParam();
  const auto& suite = default_suite();
  const int n = static_cast<int>(suite.size());
  int planner_ok = 0, independent_ok = 0;
  std::map<std::string, std::pair<int, int>> per_family;  // verified by both, total
  std::vector<std::string> failures;
#ifdef OMNITRAJ_SANITIZED_BUILD
  constexpr int kEvery = 5;
#else
  constexpr int kEvery = 1;
#endif
  int runs = 0;
  for (std::size_t k = 0; k < suite.size(); k += kEvery) {
    const SuiteProblem& s = suite[k];
    ++runs;
    ProblemSpec spec = s.problem;
    spec.settings.attitude_map = map;
    spec.settings.time_limit = 1e6;
    spec.settings.feasibility_time = 1e6;
    Planner planner(spec);
    const PlanResult r = planner.plan();
    // As `omnitraj plan` writes it (its default --sample-dt).
    const nlohmann::json traj = trajectory_to_json(r, planner.model(), 0.01);
    const testing::IndependentReport rep = testing::independent_check(traj, spec);
    planner_ok += r.usable();
    independent_ok += rep.ok();
    auto& f = per_family[s.family];
    ++f.second;
    if (r.usable() && rep.ok()) {
      ++f.first;
    } else {
      failures.push_back(fmt::format(
          "{}: planner {}, independent check {} ({}); body {:.3f} m outside, {} rounds",
          s.name, r.usable() ? "verified" : "not verified", rep.ok() ? "passes" : "rejects",
          rep.failures.empty() ? "-" : rep.failures.front(), r.check.body_outside,
          std::max<std::size_t>(1, r.feasibility.rounds.size())));
    }
    // The claim that matters most: never "verified" when the independent check says no.
    EXPECT_TRUE(!r.usable() || rep.ok())
        << s.name << " (" << map << "): claimed verified, independent check: "
        << (rep.failures.empty() ? "" : rep.failures.front());
  }
  std::string table;
  for (const auto& [family, f] : per_family)
    table += fmt::format("  {:14} {:2}/{:2}\n", family, f.first, f.second);
  for (const std::string& f : failures) table += "  " + f + "\n";
  std::printf("%s: planner %d/%d, independent %d/%d\n%s", map.c_str(), planner_ok, runs,
              independent_ok, runs, table.c_str());
  if (kEvery > 1) return;
  EXPECT_EQ(runs, n);
  const int need = static_cast<int>(std::ceil(0.99 * n));
  EXPECT_GE(planner_ok, need) << map << ": planner verified " << planner_ok << "/" << n << "\n"
                              << table;
  EXPECT_GE(independent_ok, need) << map << ": independent check passed " << independent_ok
                                  << "/" << n << "\n" << table;
}

INSTANTIATE_TEST_SUITE_P(EveryMap, SuiteVerified,
                         ::testing::Values("stereographic", "euler_zyx", "lie_algebra"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace omnitraj
