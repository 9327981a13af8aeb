// The bench runner's time to target on hand-made rows: the target is the best verified
// penalty-form cost of the same problem, attitude map and settings plus the gap; the time is
// the first traced time at or below it, the median over the repeats, and undefined when a
// repeat never got there; unverified and constrained rows neither set a target nor get a time.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bench/bench_runner.hpp"

namespace omnitraj::bench {
namespace {

using Trace = std::vector<std::pair<double, double>>;

Row row(const std::string& problem, const std::string& solver, double cost,
        std::vector<Trace> traces, bool verified = true, const std::string& form = "penalty") {
  Row r;
  r.problem = problem;
  r.solver = solver;
  r.attitude_map = "stereographic";
  r.form = form;
  r.status = "converged";
  r.verified = verified;
  r.cost = cost;
  r.pieces = 2;
  r.solve_time_ms = traces.empty() || traces[0].empty() ? 0.0 : traces[0].back().first;
  r.traces = std::move(traces);
  return r;
}

TEST(TimeToTarget, FirstTimeWithinTheGapOfTheGroupsBest) {
  std::vector<Row> rows = {
      row("a", "fast", 101.0, {{{0.0, 500.0}, {1.0, 120.0}, {2.0, 101.5}, {3.0, 101.0}}}),
      row("a", "slow", 100.0, {{{0.0, 500.0}, {4.0, 102.0}, {6.0, 100.9}, {9.0, 100.0}}}),
      // Another problem is its own group: its best is 50.
      row("b", "fast", 50.0, {{{0.0, 80.0}, {0.5, 50.0}}}),
  };
  set_time_to_target(rows, 0.01);
  EXPECT_DOUBLE_EQ(rows[0].target_cost, 101.0);  // 100 + 0.01 * 100
  EXPECT_DOUBLE_EQ(rows[1].target_cost, 101.0);
  EXPECT_DOUBLE_EQ(rows[0].time_to_target_ms, 3.0);  // 101.5 is not yet within
  EXPECT_DOUBLE_EQ(rows[1].time_to_target_ms, 6.0);
  EXPECT_DOUBLE_EQ(rows[2].target_cost, 50.5);
  EXPECT_DOUBLE_EQ(rows[2].time_to_target_ms, 0.5);

  // A tighter gap: only the best run gets there.
  set_time_to_target(rows, 1e-3);
  EXPECT_TRUE(std::isnan(rows[0].time_to_target_ms));
  EXPECT_DOUBLE_EQ(rows[1].time_to_target_ms, 9.0);
}

TEST(TimeToTarget, MedianOverRepeatsAndUndefinedWhenOneRepeatMisses) {
  std::vector<Row> rows = {
      row("a", "x", 10.0, {{{0.0, 20.0}, {1.0, 10.0}}, {{0.0, 20.0}, {3.0, 10.0}},
                           {{0.0, 20.0}, {2.0, 10.0}}}),
      row("a", "y", 10.0, {{{0.0, 20.0}, {1.0, 10.0}}, {{0.0, 20.0}, {1.0, 10.5}}}),
  };
  set_time_to_target(rows, 0.0);
  EXPECT_DOUBLE_EQ(rows[0].time_to_target_ms, 2.0);
  EXPECT_TRUE(std::isnan(rows[1].time_to_target_ms));
}

TEST(TimeToTarget, UnverifiedAndConstrainedRowsNeitherSetNorGetATarget) {
  std::vector<Row> rows = {
      row("a", "ok", 100.0, {{{0.0, 300.0}, {5.0, 100.0}}}),
      row("a", "bad", 1.0, {{{0.0, 300.0}, {1.0, 1.0}}}, /*verified=*/false),
      row("a", "hard", 2.0, {{{0.0, 300.0}, {1.0, 2.0}}}, true, "constrained"),
  };
  set_time_to_target(rows, 0.0);
  EXPECT_DOUBLE_EQ(rows[0].target_cost, 100.0);
  EXPECT_DOUBLE_EQ(rows[0].time_to_target_ms, 5.0);
  for (size_t i : {1u, 2u}) {
    EXPECT_TRUE(std::isnan(rows[i].target_cost)) << rows[i].solver;
    EXPECT_TRUE(std::isnan(rows[i].time_to_target_ms)) << rows[i].solver;
  }
}

TEST(TimeToTarget, TableAndRowsCarryIt) {
  std::vector<Row> rows = {
      row("a", "lbfgs", 100.0, {{{0.0, 300.0}, {2.0, 100.0}}}),
      row("a", "other", 100.0, {{{0.0, 300.0}, {1.0, 150.0}, {8.0, 100.0}}}),
  };
  set_time_to_target(rows, 0.01);
  const std::string table = format_table(rows);
  for (const char* h : {"reached", "ms to tgt", "tgt x lbfgs"})
    EXPECT_NE(table.find(h), std::string::npos) << h << "\n" << table;
  EXPECT_NE(table.find("4.00"), std::string::npos) << table;  // other / lbfgs at the target
  const auto j = to_json(rows[1]);
  EXPECT_DOUBLE_EQ(j["target_cost"].get<double>(), 101.0);
  EXPECT_DOUBLE_EQ(j["time_to_target_ms"].get<double>(), 8.0);
  EXPECT_NE(to_csv(rows).find("time_to_target_ms"), std::string::npos);
}

}  // namespace
}  // namespace omnitraj::bench
