// The numbers of `omnitraj study report` on a small database made by hand: two solvers of one
// attitude map on four problems in two families, every expected value worked out below from
// the definitions (docs/studies.md), and the Markdown that shows them.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "study/report.hpp"
#include "study/results_db.hpp"
#include "study/sqlite.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj::testing {
namespace {

using nlohmann::json;
using namespace omnitraj::study;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A: lbfgs, B: nlopt_lbfgs, both stereographic without settings (so they share targets).
//   problem  family  A: outcome solve cost trace          B: outcome solve cost trace
//   p1       slot    verified 10 100   (0,200)(5,101)(10,100)   verified 20 100.5 (0,200)(8,100.9)(20,100.5)
//   p2       slot    verified 20  50   (0,90)(20,50)            verified 10  51   (0,90)(10,51)
//   p3       walls   verified 30  10   (0,20)(30,10)            crash
//   p4       walls   not_verified 40 5                          verified 60   6   (0,9)(60,6)
std::string make_database(const TempDir& dir) {
  StudyInfo info;
  info.name = "hand";
  info.hash = "0123456789abcdef";
  info.target_gap = 0.01;
  json problems = json::array(), variants = json::array();
  for (const char* p : {"p1", "p2", "p3", "p4"}) problems.push_back({{"name", p}});
  const std::vector<StudyVariant> vs = {{"lbfgs/stereographic", "lbfgs", "stereographic", {}},
                                        {"nlopt_lbfgs/stereographic", "nlopt_lbfgs", "stereographic", {}}};
  for (const StudyVariant& v : vs) variants.push_back(v.to_json());
  info.identity = {{"problems", problems}, {"variants", variants}, {"repeats", 1}};
  const std::string path = dir.file("hand.db");
  ResultsDb db = ResultsDb::create(path, info);
  db.put_variants(vs);
  for (const char* p : {"p1", "p2", "p3", "p4"}) {
    StudyProblem source;
    source.name = p;
    source.family = std::string(p) < "p3" ? "slot" : "walls";
    BuiltProblem built;
    built.ok = true;
    built.hash = std::string("h") + p;
    built.document = json::object();
    db.put_problem(source, built);
  }
  int index = 0;
  const auto run = [&](const std::string& problem, int variant, const std::string& outcome,
                       double solve, double cost, std::vector<std::pair<double, double>> trace) {
    RunRecord r;
    r.problem = problem;
    r.variant = vs[variant].name;
    r.key = problem + "|" + r.variant + "|0";
    r.index = index++;
    r.outcome = outcome;
    if (outcome != "crash") {
      r.result = {{"form", "penalty"}, {"attitude_map", "stereographic"}, {"solver", vs[variant].solver},
                  {"solve_time_ms", solve}, {"cost", cost},
                  {"certified", outcome == "verified" && problem == "p1"}};  // p1's certified
    }
    r.trace = std::move(trace);
    r.shard = "1/1";
    r.host = "test";
    r.finished_at = "2026-12-17T00:00:00Z";
    db.record(r);
  };
  run("p1", 0, "verified", 10, 100, {{0, 200}, {5, 101}, {10, 100}});
  run("p1", 1, "verified", 20, 100.5, {{0, 200}, {8, 100.9}, {20, 100.5}});
  run("p2", 0, "verified", 20, 50, {{0, 90}, {20, 50}});
  run("p2", 1, "verified", 10, 51, {{0, 90}, {10, 51}});
  run("p3", 0, "verified", 30, 10, {{0, 20}, {30, 10}});
  run("p3", 1, "crash", 0, 0, {});
  run("p4", 0, "not_verified", 40, 5, {{0, 9}, {40, 5}});
  run("p4", 1, "verified", 60, 6, {{0, 9}, {60, 6}});
  return path;
}

TEST(StudyReport, NumbersMatchTheHandComputation) {
  TempDir dir;
  ResultsDb db = ResultsDb::open_existing(make_database(dir));
  const StudyReport rep = analyse(db);
  EXPECT_EQ(rep.runs, 8);
  EXPECT_EQ(rep.expected, 8);
  ASSERT_EQ(rep.summaries.size(), 2u);
  const VariantSummary& a = rep.summaries[0];
  const VariantSummary& b = rep.summaries[1];
  // Success: A 3 of 4, B 3 of 4 (one crash). Wilson, z = 1.959964: p = 0.75, z^2/n = 0.96037,
  // centre (0.75 + 0.48018) / 1.96037 = 0.62753, half 1.95996 sqrt(0.046875 + 0.060023) /
  // 1.96037 = 0.32688: [0.30064, 0.95441].
  EXPECT_EQ(a.runs, 4);
  EXPECT_EQ(a.verified, 3);
  EXPECT_EQ(a.certified, 1);
  EXPECT_EQ(b.certified, 1);
  EXPECT_EQ(a.uncertain, 0);
  EXPECT_EQ(b.uncertain, 1) << "the crash has no certificate on record";
  EXPECT_EQ(b.crashes, 1);
  EXPECT_NEAR(a.success.lo, 0.300642, 1e-6);
  EXPECT_NEAR(a.success.hi, 0.954413, 1e-6);
  // Solve times of verified runs: A {10, 20, 30}: median 20, quartiles 15 and 25 (type 7);
  // B {10, 20, 60}: 20, 15, 40.
  EXPECT_DOUBLE_EQ(a.solve_ms.median, 20);
  EXPECT_DOUBLE_EQ(a.solve_ms.q1, 15);
  EXPECT_DOUBLE_EQ(a.solve_ms.q3, 25);
  EXPECT_DOUBLE_EQ(b.solve_ms.q3, 40);
  // Time to target (gap 1 %): p1 f* = 100, target 101: A at 5, B at 8 ms; p2 f* = 50, target
  // 50.5: A at 20, B never (51); p3 only A, f* = 10, target 10.1: 30; p4 only B, f* = 6,
  // target 6.06: 60. A {5, 20, 30}: median 20, q1 12.5; B {8, 60}: median 34.
  EXPECT_DOUBLE_EQ(a.target_ms.median, 20);
  EXPECT_DOUBLE_EQ(a.target_ms.q1, 12.5);
  EXPECT_DOUBLE_EQ(b.target_ms.median, 34);
  // Costs A {100, 50, 10}: median 50, q1 30, q3 75.
  EXPECT_DOUBLE_EQ(a.cost.median, 50);
  EXPECT_DOUBLE_EQ(a.cost.q1, 30);
  EXPECT_DOUBLE_EQ(a.cost.q3, 75);

  // Paired: one comparison per measure (one pair of variants), Holm = raw p then.
  ASSERT_EQ(rep.comparisons.size(), 3u);
  const PairedComparison& solve = rep.comparisons[0];
  const PairedComparison& target = rep.comparisons[1];
  const PairedComparison& cost = rep.comparisons[2];
  EXPECT_EQ(solve.measure, "solve_time_ms");
  // Solve: p1 (10, 20) and p2 (20, 10): d = -10, +10, tied ranks 1.5 each, W+ = W- = 1.5:
  // the normal approximation gives |W - 1.5| - 0.5 < 0, p = 1. Median of 10/20 and 20/10 is
  // 1.25.
  EXPECT_EQ(solve.test.pairs, 2);
  EXPECT_EQ(solve.test.wins_a, 1);
  EXPECT_EQ(solve.test.wins_b, 1);
  EXPECT_DOUBLE_EQ(solve.test.p_value, 1.0);
  EXPECT_DOUBLE_EQ(solve.median_ratio, 1.25);
  // Target: only p1 (5 vs 8): n = 1, W- = 1, exact two-sided p = 2 * 1/2 = 1, effect +1.
  EXPECT_EQ(target.test.pairs, 1);
  EXPECT_DOUBLE_EQ(target.test.effect_size, 1.0);
  EXPECT_DOUBLE_EQ(target.test.p_value, 1.0);
  // Cost (same map and settings, so compared): p1 (100, 100.5), p2 (50, 51): d = -0.5, -1,
  // ranks 1, 2, W+ = 0; exact: W+ = 0 in 1 of 4 sign patterns, two-sided p = 0.5; effect
  // (3 - 0) / 3 = 1; median ratio (100/100.5 + 50/51) / 2 = 0.987709.
  EXPECT_EQ(cost.test.wins_a, 2);
  EXPECT_TRUE(cost.test.exact);
  EXPECT_DOUBLE_EQ(cost.test.p_value, 0.5);
  EXPECT_DOUBLE_EQ(cost.p_holm, 0.5);
  EXPECT_DOUBLE_EQ(cost.test.effect_size, 1.0);
  EXPECT_NEAR(cost.median_ratio, 0.5 * (100 / 100.5 + 50.0 / 51.0), 1e-12);

  // Profiles. Time to target per problem: A (5, 20, 30, -), B (8, -, -, 60). Ratios: p1 A 1,
  // B 1.6; p2 A 1; p3 A 1; p4 B 1. rho_A(1) = 3/4, rho_B(1) = 1/4, rho_B(1.6) = 2/4.
  ASSERT_EQ(rep.profiles.size(), 2u);
  const Profile& tp = rep.profiles[0].profile;
  EXPECT_DOUBLE_EQ(tp.at(0, 1.0), 0.75);
  EXPECT_DOUBLE_EQ(tp.at(1, 1.0), 0.25);
  EXPECT_DOUBLE_EQ(tp.at(1, 1.59), 0.25);
  EXPECT_DOUBLE_EQ(tp.at(1, 1.6), 0.5);
  EXPECT_DOUBLE_EQ(tp.at(1, kInf), 0.5);
  // Cost: A (100, 50, 10, -) [p4 not verified], B (100.5, 51, -, 6): B within 1.005 on p1,
  // 1.02 on p2, best on p4.
  const Profile& cp = rep.profiles[1].profile;
  EXPECT_DOUBLE_EQ(cp.at(0, 1.0), 0.75);
  EXPECT_DOUBLE_EQ(cp.at(1, 1.0), 0.25);
  EXPECT_DOUBLE_EQ(cp.at(1, 1.01), 0.5);
  EXPECT_DOUBLE_EQ(cp.at(1, 1.02), 0.75);

  // Budgets: decades from 10 (the fastest verified run) past 60: 10 and 100 ms. Within 10 ms:
  // A p1, B p2: 1/4 each; within 100 ms: 3/4 each.
  ASSERT_EQ(rep.budgets_ms, (std::vector<double>{10, 100}));
  EXPECT_EQ(rep.within_budget[0], (std::vector<double>{0.25, 0.75}));
  EXPECT_EQ(rep.within_budget[1], (std::vector<double>{0.25, 0.75}));

  // Families: slot 2 of 2 for both; walls 1 of 2 for both. Wilson(1, 2) = [0.09453, 0.90547].
  ASSERT_EQ(rep.families.size(), 4u);
  EXPECT_EQ(rep.families[0].family, "slot");
  EXPECT_EQ(rep.families[0].verified, 2);
  EXPECT_EQ(rep.families[2].family, "walls");
  EXPECT_EQ(rep.families[2].verified, 1);
  EXPECT_NEAR(rep.families[2].success.lo, 0.094531, 1e-6);
  EXPECT_NEAR(rep.families[2].success.hi, 0.905469, 1e-6);

  const std::string md = to_markdown(rep, true, "test");
  EXPECT_NE(md.find("| lbfgs/stereographic | 4 | 3 (75.0 %) | [30.1, 95.4] % | 1 (25.0 %) | 0 | 0 "
                    "| 0 | 0 | 20 [15, 25] | 20 [12.5, 25] | 50 [30, 75] |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| cost | lbfgs/stereographic | nlopt_lbfgs/stereographic | 2 | 2 | 0 | 0 | "
                    "0.988 | +1.00 | 0.5000 | 0.5000 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| nlopt_lbfgs/stereographic | 0.250 | 0.250 | 0.500 | 0.500 | 0.500 | 0.500 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("![time to target](profile_time_to_target.png)"), std::string::npos);
  EXPECT_NE(md.find("| walls | nlopt_lbfgs/stereographic | 2 | 1 (50.0 %) | [9.5, 90.5] % | 60 [60, 60] |"),
            std::string::npos)
      << md;
  const auto files = figure_data(rep);
  ASSERT_TRUE(files.count("success_budget.csv"));
  EXPECT_NE(files.at("success_budget.csv").find("\"nlopt_lbfgs/stereographic\",60,0.75\n"), std::string::npos)
      << files.at("success_budget.csv");
  EXPECT_EQ(files.at("profile_time_to_target.csv"),
            "tau,\"lbfgs/stereographic\",\"nlopt_lbfgs/stereographic\"\n1,0.75,0.25\n1.6000000000000001,0.75,0.5\n");
}

TEST(StudyReport, TheCommandWritesTheReportAndItsFigures) {
  TempDir dir;
  const std::string db = make_database(dir);
  const CliRun r = run_omnitraj(dir, "study report " + shell_quote(db) + " -o " + shell_quote(dir.file("rep")) + " --no-figures");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = slurp(dir.file("rep/report.md"));
  EXPECT_NE(md.find("# Study report: hand"), std::string::npos);
  EXPECT_NE(md.find("8 runs of 8 (complete)"), std::string::npos) << md;
  EXPECT_EQ(md.find("!["), std::string::npos) << "no figure links without figures";
  std::vector<std::string> tried;
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib (Debian: python3-matplotlib)";
  const CliRun f = run_omnitraj(dir, "study report " + shell_quote(db) + " -o " + shell_quote(dir.file("rep2")));
  ASSERT_EQ(f.exit_code, 0) << f.err << f.out;
  for (const char* png : {"profile_time_to_target.png", "profile_cost.png", "success_budget.png"})
    EXPECT_GT(std::filesystem::file_size(dir.file(std::string("rep2/") + png)), 1000u) << png;
}

// A database of schema 1 (before `certified`): read as it is, with the certificate "not
// recorded"; opened for writing, brought to schema 2; and a schema-1 shard merges into it.
TEST(StudyReport, ASchemaOneDatabaseIsReadUpgradedAndMerged) {
  TempDir dir;
  const std::string path = make_database(dir);
  const auto to_v1 = [](const std::string& file) {
    Database raw(file, Database::Mode::read_write);
    raw.exec("ALTER TABLE runs DROP COLUMN certified; ALTER TABLE runs DROP COLUMN not_certified; "
             "ALTER TABLE runs DROP COLUMN certified_clearance_m; "
             "UPDATE meta SET value = 'omnitraj-results/1' WHERE key = 'schema'");
  };
  std::filesystem::copy_file(path, dir.file("part.db"));
  to_v1(path);
  to_v1(dir.file("part.db"));
  {
    ResultsDb old = ResultsDb::open_existing(path);  // read-only: as it is
    const StudyReport rep = analyse(old);
    EXPECT_EQ(rep.summaries[0].verified, 3);
    EXPECT_EQ(rep.summaries[0].uncertain, 4);
    for (const RunRecord& r : old.runs()) EXPECT_FALSE(r.result.contains("certified"));
    EXPECT_NE(to_markdown(rep, false, "test").find("| not recorded |"), std::string::npos);
  }
  {
    ResultsDb upgraded = ResultsDb::open_existing(path, true);
    RunRecord r;
    r.key = "p9|lbfgs/stereographic|0";
    r.index = 99;
    r.problem = "p1";
    r.variant = "lbfgs/stereographic";
    r.outcome = "verified";
    r.result = {{"certified", true}, {"not_certified", ""}, {"certified_clearance_m", 0.02}};
    r.shard = "1/1";
    r.host = "test";
    r.finished_at = "2026-12-25T00:00:00Z";
    upgraded.record(r);
    // A schema-1 shard of the same study: its runs are there already (nothing added, no
    // refusal over the column it lacks).
    EXPECT_EQ(upgraded.merge_from(dir.file("part.db")).first, 0);
  }
  ResultsDb again = ResultsDb::open_existing(path);
  int certified = 0;
  for (const RunRecord& r : again.runs()) {
    certified += r.result.value("certified", false);
    if (r.result.value("certified", false))
      EXPECT_EQ(r.result["certified_clearance_m"].get<double>(), 0.02);
  }
  EXPECT_EQ(certified, 1);
}

}  // namespace
}  // namespace omnitraj::testing
