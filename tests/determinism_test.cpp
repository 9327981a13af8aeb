// Determinism: the same input and options give the same output files, byte for byte, on
// repeated runs and whatever the thread settings of the libraries underneath (OpenMP, BLAS).
// The one field that cannot repeat is "solve_time_ms", a wall-clock measurement; it is the
// only line allowed to differ, and the test checks that it is the only one that does.
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "plugins/builtins.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"
#include "io/problem_writer.hpp"
#include "support/optional_solvers.hpp"
#include "support/run_binary.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;
using testing::run_omnitraj;
using testing::shell_quote;
using testing::TempDir;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Expects the two files equal line by line except for lines holding one of `timing_keys`.
void expect_same_but_timing(const std::string& a, const std::string& b,
                            const std::vector<std::string>& timing_keys) {
  const auto la = lines_of(a), lb = lines_of(b);
  ASSERT_EQ(la.size(), lb.size());
  ASSERT_GT(la.size(), 10u);
  int differing = 0;
  for (size_t i = 0; i < la.size(); ++i) {
    if (la[i] == lb[i]) continue;
    bool timing = false;
    for (const std::string& key : timing_keys)
      timing = timing || (la[i].find("\"" + key + "\"") != std::string::npos &&
                          lb[i].find("\"" + key + "\"") != std::string::npos);
    EXPECT_TRUE(timing) << "line " << i + 1 << " differs:\n  " << la[i] << "\n  " << lb[i];
    ++differing;
  }
  EXPECT_LE(differing, static_cast<int>(timing_keys.size()));
}

struct Case {
  std::string scenario, solver, map;
};

class PlanDeterminism : public ::testing::TestWithParam<Case> {};

TEST_P(PlanDeterminism, SameFileOnEveryRunAndThreadSetting) {
  register_builtins();
  const Case c = GetParam();
  OMNITRAJ_SKIP_WITHOUT_SOLVERS(c.solver);
  TempDir dir;
  // Only the solver's own criteria may stop it: a wall-clock time limit (reached by a slow
  // build, e.g. under the sanitizers) would end the runs at different iterations.
  ProblemSpec spec = scenario(c.scenario);
  spec.settings.time_limit = 3600;
  write_problem(dir.file("problem.json"), spec);
  const std::string base = "plan " + shell_quote(dir.file("problem.json")) + " --solver " +
                           c.solver + " --attitude-map " + c.map + " -q -o ";
  const std::vector<std::string> envs = {
      "", "OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1",
      "OMP_NUM_THREADS=2 OPENBLAS_NUM_THREADS=2 OMP_DYNAMIC=true"};
  std::vector<std::string> files;
  for (size_t k = 0; k < envs.size(); ++k) {
    const std::string out = dir.file("t" + std::to_string(k) + ".json");
    const testing::CliRun r = run_omnitraj(dir, base + shell_quote(out), envs[k]);
    ASSERT_EQ(r.exit_code, 0) << envs[k] << "\n" << r.out << r.err;
    files.push_back(testing::slurp(out));
  }
  // And once more with the first setting: a repeated run, not only another environment.
  const testing::CliRun again = run_omnitraj(dir, base + shell_quote(dir.file("again.json")));
  ASSERT_EQ(again.exit_code, 0);
  files.push_back(testing::slurp(dir.file("again.json")));
  for (size_t k = 1; k < files.size(); ++k) expect_same_but_timing(files[0], files[k], {"solve_time_ms"});
}

INSTANTIATE_TEST_SUITE_P(
    Solvers, PlanDeterminism,
    ::testing::Values(Case{"slot", "lbfgs", "stereographic"},
                      Case{"tilted_slot", "lbfgs", "lie_algebra"},
                      Case{"pitch_up", "lbfgs", "euler_zyx"},
                      Case{"slot", "ceres_lbfgs", "stereographic"},
                      Case{"open_space", "ipopt", "stereographic"}),
    [](const auto& info) { return info.param.scenario + "_" + info.param.solver; });

// In one process: two planners on the same problem give bit-identical coefficients.
TEST(Determinism, RepeatedPlansInOneProcessAreBitIdentical) {
  register_builtins();
  for (const char* map : {"stereographic", "euler_zyx", "lie_algebra"}) {
    ProblemSpec spec = scenario("tilted_slot");
    spec.settings.attitude_map = map;
    const PlanResult a = Planner(spec).plan();
    const PlanResult b = Planner(spec).plan();
    const auto& ca = a.trajectory.coefficients();
    const auto& cb = b.trajectory.coefficients();
    ASSERT_EQ(ca.size(), cb.size()) << map;
    EXPECT_EQ(std::memcmp(ca.data(), cb.data(), sizeof(double) * ca.size()), 0) << map;
    EXPECT_EQ(std::memcmp(a.trajectory.durations().data(), b.trajectory.durations().data(),
                          sizeof(double) * a.trajectory.durations().size()),
              0)
        << map;
    EXPECT_EQ(a.summary.iterations, b.summary.iterations) << map;
  }
}

// settings.threads: the objective (value and gradient) and a whole plan are bit-identical for
// every thread count, because each piece's integrals are kept apart and summed in order.
TEST(Determinism, ObjectiveAndPlanAreBitIdenticalForAnyThreadCount) {
  register_builtins();
  for (const char* map : {"stereographic", "euler_zyx", "lie_algebra"}) {
    SCOPED_TRACE(map);
    ProblemSpec spec = scenario("tilted_slot");
    spec.settings.attitude_map = map;
    spec.settings.time_limit = 3600;
    Planner one(spec);
    VecX x = one.initial_guess();
    for (int i = 0; i < x.size(); ++i) x[i] += 0.02 * std::sin(1.7 * i);  // some terms active
    VecX g1(x.size());
    const double f1 = one.objective().evaluate(x, g1);
    const PlanResult p1 = one.plan();
    for (int threads : {2, 3, 0}) {
      SCOPED_TRACE(threads);
      ProblemSpec s = spec;
      s.settings.threads = threads;
      Planner many(s);
      VecX g(x.size());
      const double f = many.objective().evaluate(x, g);
      EXPECT_EQ(std::memcmp(&f, &f1, sizeof f), 0);
      EXPECT_EQ(std::memcmp(g.data(), g1.data(), sizeof(double) * g.size()), 0);
      const PlanResult p = many.plan();
      const auto& ca = p1.trajectory.coefficients();
      const auto& cb = p.trajectory.coefficients();
      ASSERT_EQ(ca.size(), cb.size());
      EXPECT_EQ(std::memcmp(ca.data(), cb.data(), sizeof(double) * ca.size()), 0);
      EXPECT_EQ(p.summary.iterations, p1.summary.iterations);
    }
  }
}

TEST(Determinism, AThreadCountOutsideTheRangeIsRefused) {
  register_builtins();
  ProblemSpec spec = scenario("slot");
  spec.settings.threads = -1;
  try {
    Planner p(spec);
    ADD_FAILURE() << "threads = -1 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("settings.threads"), std::string::npos) << e.what();
  }
}

TEST(Determinism, SimulationFileIsBitIdentical) {
  register_builtins();
  TempDir dir;
  write_problem(dir.file("problem.json"), scenario("slot"));
  ASSERT_EQ(run_omnitraj(dir, "plan " + shell_quote(dir.file("problem.json")) + " -q -o " +
                                  shell_quote(dir.file("traj.json")))
                .exit_code,
            0);
  const std::string args = "simulate " + shell_quote(dir.file("problem.json")) + " " +
                           shell_quote(dir.file("traj.json")) +
                           " --wind 0.5 0 0 --torque-noise 0.05 --seed 3 -q -o ";
  ASSERT_EQ(run_omnitraj(dir, args + shell_quote(dir.file("a.json"))).exit_code, 0);
  ASSERT_EQ(run_omnitraj(dir, args + shell_quote(dir.file("b.json")), "OMP_NUM_THREADS=2")
                .exit_code,
            0);
  const std::string a = testing::slurp(dir.file("a.json")), b = testing::slurp(dir.file("b.json"));
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b);
}

// The robustness bench runs jobs in parallel processes: its rows must not depend on how many.
TEST(Determinism, RobustnessRowsDoNotDependOnJobs) {
  TempDir dir;
  if (run_omnitraj(dir, "bench robustness --help").exit_code != 0)
    GTEST_SKIP() << "no 'bench' command in this build";
  // Iterations, not the clock, end every solve and the loop: no time limit, loop budget or
  // deadline can be reached on a slow or loaded machine (a sanitized build).
  const std::string args =
      "bench robustness --family slot --cases 2 --max-iterations 150 --time-limit 3600 "
      "--feasibility-time 1e6 --grace 3600 -q --jsonl ";
  const testing::CliRun one = run_omnitraj(dir, args + shell_quote(dir.file("one.jsonl")) + " --jobs 1");
  const testing::CliRun two = run_omnitraj(dir, args + shell_quote(dir.file("two.jsonl")) + " --jobs 2");
  ASSERT_EQ(one.exit_code, 0) << one.out << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.out << two.err;
  const auto a = lines_of(testing::slurp(dir.file("one.jsonl")));
  const auto b = lines_of(testing::slurp(dir.file("two.jsonl")));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 6u);  // 2 slots x 3 attitude maps
  for (size_t i = 0; i < a.size(); ++i) {
    json ra = json::parse(a[i]), rb = json::parse(b[i]);
    for (json* r : {&ra, &rb}) r->erase("wall_ms"), r->erase("solve_time_ms");
    EXPECT_EQ(ra, rb) << "row " << i;
    EXPECT_EQ(ra["settings"]["feasibility_time"].get<double>(), 1e6) << ra.dump();
  }
}

}  // namespace
}  // namespace omnitraj
