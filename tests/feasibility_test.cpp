// The feasibility loop (planner/feasibility.hpp): the objective's per-(term, piece) weight
// multipliers (their gradient against finite differences, and that they do scale the terms),
// hard suite problems that fail with the loop off and pass with it on (judged by the
// independent check on the written file too), the budget-exhausted path, a stop by the callback,
// bad settings (exit 2, nothing written) and determinism.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/hard_suite.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"
#include "support/active_point.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"
#include "verify/finite_difference.hpp"
#include "verify/independent_check.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;
using testing::read_json;
using testing::run_omnitraj;
using testing::shell_quote;
using testing::TempDir;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A perturbed, sped-up initial guess of the slot scenario, where every term is active.
struct ActivePoint {
  Planner planner;
  VecX x;
};

ActivePoint active_slot_point() {
  ProblemSpec spec = scenario("slot");
  spec.settings.samples_per_piece = 8;
  ActivePoint a{Planner(spec), {}};
  a.x = testing::active_point(a.planner, 5);
  return a;
}

TEST(FeasibilityObjective, MultipliersScaleTheTermsPerPiece) {
  ActivePoint a = active_slot_point();
  TrajectoryObjective& f = a.planner.objective();
  const int pieces = a.planner.model().layout.pieces;
  VecX g(a.x.size());
  f.evaluate(a.x, g);
  const CostParts unit = f.parts();
  for (double t : unit.terms) ASSERT_GT(t, 0.0) << "the point leaves a term inactive";
  // Term 0 times 3 on every piece: its part triples, the others stay.
  for (int i = 0; i < pieces; ++i) f.set_multiplier(0, i, 3.0);
  f.evaluate(a.x, g);
  EXPECT_NEAR(f.parts().terms[0], 3.0 * unit.terms[0], 1e-12 * unit.terms[0]);
  for (std::size_t k = 1; k < unit.terms.size(); ++k)
    EXPECT_EQ(f.parts().terms[k], unit.terms[k]);
  // Back to 1: bit-identical to the start.
  f.reset_multipliers();
  EXPECT_EQ(f.evaluate(a.x, g), unit.total);
  EXPECT_THROW(f.set_multiplier(0, pieces, 2.0), std::invalid_argument);
  EXPECT_THROW(f.set_multiplier(0, 0, 0.0), std::invalid_argument);
}

TEST(FeasibilityObjective, GradientWithNonUnitMultipliersMatchesFiniteDifferences) {
  ActivePoint a = active_slot_point();
  TrajectoryObjective& f = a.planner.objective();
  const std::size_t terms = a.planner.model().terms.size();
  const int pieces = a.planner.model().layout.pieces;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> factor(0.0, 2.0);
  for (std::size_t k = 0; k < terms; ++k)
    for (int i = 0; i < pieces; ++i) f.set_multiplier(k, i, std::pow(10.0, factor(rng)));
  VecX g(a.x.size());
  f.evaluate(a.x, g);
  for (double t : f.parts().terms) ASSERT_GT(t, 0.0);
  testing::expect_gradient_matches_differences(f, a.x);
}

// A suite problem with settings changed and the body scaled by `body_scale`, written to `dir`.
std::string write_case(const TempDir& dir, const std::string& family, int index,
                       const json& settings = json::object(), const std::string& tag = "",
                       double body_scale = 1.0) {
  SuiteProblem p = make_suite_problem(family, 1, index);
  for (Vec3& v : p.problem.vehicle.shape) v *= body_scale;
  json doc = problem_to_json(p.problem);
  for (auto it = settings.begin(); it != settings.end(); ++it) doc["settings"][it.key()] = *it;
  const std::string path = dir.file(p.name + tag + ".json");
  std::ofstream(path) << doc.dump(1);
  return path;
}

struct HardCase {
  const char* family;
  int index;
  const char* map;
};

// Measured with gcc: each of these fails with the loop off (the body crosses the corridor) and
// passes with it; walls 10's first solve spends max_iterations. A single solve's verdict
// depends on the last bits (clang's build verifies two of them without the loop), so the test
// asks that at least two fail off, and that every one passes on, judged by the independent
// check too. The clock is taken out (time_limit, feasibility_time lifted).
const HardCase kHardCases[] = {{"slot", 5, "stereographic"},
                               {"tilted_window", 3, "stereographic"},
                               {"floor_hole", 3, "lie_algebra"},
                               {"floor_hole", 11, "euler_zyx"},
                               {"walls", 10, "stereographic"}};

TEST(FeasibilityHard, HardCasesFailWithTheLoopOffAndVerifyWithItOn) {
  int failed_off = 0;
  for (const HardCase& c : kHardCases) {
    SCOPED_TRACE(fmt::format("{} {} {}", c.family, c.index, c.map));
    TempDir dir;
    const json no_clock = {{"time_limit", 1e6}, {"feasibility_time", 1e6}};
    json off_settings = no_clock;
    off_settings["feasibility_rounds"] = 0;
    const std::string off = write_case(dir, c.family, c.index, off_settings, "-off");
    const std::string on = write_case(dir, c.family, c.index, no_clock);
    const std::string map = std::string(" --attitude-map ") + c.map;
    const auto r_off = run_omnitraj(dir, "plan " + shell_quote(off) + " -o " +
                                             shell_quote(dir.file("off.json")) + map);
    ASSERT_LE(r_off.exit_code, 1) << r_off.err;
    EXPECT_FALSE(read_json(dir.file("off.json")).contains("feasibility"));
    failed_off += r_off.exit_code == 1;
    const auto r_on = run_omnitraj(dir, "plan " + shell_quote(on) + " -o " +
                                            shell_quote(dir.file("on.json")) + map);
    ASSERT_EQ(r_on.exit_code, 0) << r_on.out << r_on.err;
    const json t = read_json(dir.file("on.json"));
    if (r_off.exit_code == 1) {  // rescued: the rounds are reported
      EXPECT_TRUE(contains(r_on.out, "feasibility loop:")) << r_on.out;
      EXPECT_TRUE(contains(r_on.out, "round 2:")) << r_on.out;
      ASSERT_TRUE(t.contains("feasibility"));
      const json& F = t["feasibility"];
      EXPECT_GE(F["rounds"].get<int>(), 2);
      EXPECT_EQ(F["per_round"].size(), F["rounds"].get<std::size_t>());
      EXPECT_FALSE(F["budget_exhausted"].get<bool>());
      EXPECT_TRUE(F["per_round"].back()["verified"].get<bool>());
      EXPECT_FALSE(F["per_round"][0]["verified"].get<bool>());
      EXPECT_GT(F["max_multiplier"]["corridor"].get<double>(), 1.0);
    }
    // The independent implementation agrees with the planner's own check.
    const testing::IndependentReport rep =
        testing::independent_check_files(dir.file("on.json"), on);
    EXPECT_TRUE(rep.ok()) << (rep.failures.empty() ? "" : rep.failures.front());
  }
  EXPECT_GE(failed_off, 2) << "too few of the hard cases fail with the loop off to show it";
}

// floor_hole 1 (a 0.476 x 1.352 m hole; the 1 x 1 x 0.35 m body needs 0.41 x 1.06 m with the
// 3 cm margins) with the body 1.15 times larger and 8 cm margins: it needs 0.56 m, so the
// corridor term is violated by 4 cm or more (tolerance 1 cm) whatever the weights.
constexpr double kTooBig = 1.15;
const json kTooBigMargin = {"safety_margin", 0.08};
// The solver's own clock lifted, so that a slow or loaded machine (a sanitized build) cannot
// end a solve or the loop by time where the test asks for another reason.
const json kNoSolverClock = {"time_limit", 1e6};

TEST(FeasibilityBudget, ExhaustedBudgetExitsOneAndReportsTheRounds) {
  TempDir dir;
  const std::string p =
      write_case(dir, "floor_hole", 1,
                 {{"feasibility_rounds", 1}, {"feasibility_time", 1e6}, kTooBigMargin,
                  kNoSolverClock},
                 "", kTooBig);
  const auto r = run_omnitraj(dir, "plan " + shell_quote(p) + " -o " +
                                       shell_quote(dir.file("t.json")));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "budget (rounds) exhausted")) << r.out;
  EXPECT_TRUE(contains(r.out, "is the binding term")) << r.out;
  EXPECT_TRUE(contains(r.out, "the feasibility loop spent its budget")) << r.out;
  const json t = read_json(dir.file("t.json"));
  EXPECT_FALSE(t["verified"].get<bool>());
  ASSERT_TRUE(t.contains("feasibility"));
  EXPECT_EQ(t["feasibility"]["rounds"].get<int>(), 2);
  EXPECT_TRUE(t["feasibility"]["budget_exhausted"].get<bool>());
  EXPECT_EQ(t["feasibility"]["budget"], "rounds");
}

TEST(FeasibilityBudget, TimeBudgetEndsTheLoopAfterTheFirstSolve) {
  TempDir dir;
  const std::string p =
      write_case(dir, "floor_hole", 1, {{"feasibility_time", 1e-9}, kTooBigMargin, kNoSolverClock},
                 "", kTooBig);
  const auto r = run_omnitraj(dir, "plan " + shell_quote(p) + " -o " +
                                       shell_quote(dir.file("t.json")));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const json t = read_json(dir.file("t.json"));
  ASSERT_TRUE(t.contains("feasibility"));
  EXPECT_EQ(t["feasibility"]["rounds"].get<int>(), 1);
  EXPECT_EQ(t["feasibility"]["budget"], "time");
}

TEST(FeasibilityBudget, CallbackStopEndsTheLoop) {
  // With the loop on, this problem takes several rounds (see above); a stop in the first
  // solve must end the loop there and still return that solve's point.
  ProblemSpec spec = make_suite_problem("floor_hole", 1, 1).problem;
  for (Vec3& v : spec.vehicle.shape) v *= kTooBig;
  spec.settings.safety_margin = kTooBigMargin[1].get<double>();
  Planner planner(spec);
  int calls = 0;
  PlanResult r = planner.plan([&](const IterationInfo&) { return ++calls < 20; });
  EXPECT_EQ(r.summary.status, SolverStatus::stopped);
  EXPECT_TRUE(r.summary.usable());
  EXPECT_TRUE(r.feasibility.stopped);
  EXPECT_EQ(r.feasibility.rounds.size(), 1u);
  EXPECT_EQ(calls, 20);
}

TEST(FeasibilitySettings, BadValuesExitTwoNamingTheField) {
  const struct {
    const char* key;
    json value;
  } bad[] = {{"feasibility_rounds", -1},   {"feasibility_rounds", 1.5},
             {"feasibility_growth", 1.0},  {"feasibility_growth", 0.5},
             {"feasibility_time", "soon"}, {"feasibility_time", 0.0}};
  for (const auto& b : bad) {
    TempDir dir;
    const std::string p = write_case(dir, "slot", 0, {{b.key, b.value}});
    const auto r = run_omnitraj(dir, "plan " + shell_quote(p) + " -o " +
                                         shell_quote(dir.file("t.json")));
    EXPECT_EQ(r.exit_code, 2) << b.key << " = " << b.value.dump() << ": " << r.err;
    EXPECT_TRUE(contains(r.err, std::string("settings.") + b.key)) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("t.json"))) << b.key;
  }
}

TEST(FeasibilitySettings, NonDefaultValuesRoundTripAndDefaultsAreNotWritten) {
  ProblemSpec spec = scenario("slot");
  EXPECT_FALSE(problem_to_json(spec)["settings"].contains("feasibility_rounds"));
  spec.settings.feasibility_rounds = 3;
  spec.settings.feasibility_growth = 4.5;
  spec.settings.feasibility_time = 7.0;
  const ProblemSpec back = parse_problem(problem_to_json(spec), "mem", "");
  EXPECT_EQ(back.settings.feasibility_rounds, 3);
  EXPECT_EQ(back.settings.feasibility_growth, 4.5);
  EXPECT_EQ(back.settings.feasibility_time, 7.0);
}

// The file without its timings.
json without_times(json j) {
  j.erase("solve_time_ms");
  if (j.contains("feasibility"))
    for (json& r : j["feasibility"]["per_round"]) r.erase("time_ms");
  return j;
}

TEST(FeasibilityDeterminism, SameFileTwiceGivesTheSameRoundsAndTrajectory) {
  // The first hard case that takes two rounds or more on this build.
  bool tested = false;
  for (const HardCase& c : kHardCases) {
    TempDir dir;
    const std::string p = write_case(dir, c.family, c.index,
                                     {{"time_limit", 1e6}, {"feasibility_time", 1e6}});
    const std::string map = std::string(" --attitude-map ") + c.map;
    for (const char* out : {"a.json", "b.json"}) {
      const auto r = run_omnitraj(dir, "plan " + shell_quote(p) + " -o " +
                                           shell_quote(dir.file(out)) + map + " -q");
      EXPECT_EQ(r.exit_code, 0) << r.err;
    }
    const json a = read_json(dir.file("a.json")), b = read_json(dir.file("b.json"));
    if (!a.contains("feasibility")) continue;
    EXPECT_GE(a["feasibility"]["rounds"].get<int>(), 2);
    EXPECT_EQ(without_times(a), without_times(b)) << c.family << " " << c.index;
    tested = true;
    break;
  }
  EXPECT_TRUE(tested) << "no hard case needed the loop";
}

}  // namespace
}  // namespace omnitraj
