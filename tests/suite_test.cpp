// `omnitraj suite` and bench/hard_suite: the default suite's size and families, its witnesses
// (and that the witness check does refuse an opening too narrow, a box too small to turn in
// and a witness moved off its path), labels, byte-identical repeats, files that read back and
// build a Planner, bad options (exit 2, nothing written), and a few problems planned.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/hard_suite.hpp"
#include "io/problem_reader.hpp"
#include "planner/planner.hpp"
#include "plugins/builtins.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CliRun;
using testing::run_omnitraj;
using testing::shell_quote;
using testing::slurp;
using testing::TempDir;

// The default suite, made once for the library tests (the map family runs the front end).
const std::vector<SuiteProblem>& default_suite() {
  static const std::vector<SuiteProblem> suite = make_hard_suite(suite_families(), 1, 60);
  return suite;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool is_constructed(const std::string& family) { return family != "map"; }

std::vector<std::string> json_files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class SuiteTest : public ::testing::Test {
 protected:
  void SetUp() override { register_builtins(); }
};

// ---------------------------------------------------------------- the library

TEST_F(SuiteTest, DefaultSuiteHasSixtyProblemsAndEveryFamily) {
  const auto& suite = default_suite();
  EXPECT_GE(suite.size(), 60u);
  std::map<std::string, int> per_family;
  std::set<std::string> names;
  for (const SuiteProblem& s : suite) {
    ++per_family[s.family];
    EXPECT_TRUE(names.insert(s.name).second) << "repeated name " << s.name;
  }
  for (const std::string& f : suite_families()) EXPECT_GE(per_family[f], 12) << f;
  EXPECT_GE(per_family["floor_hole"], 12);
}

TEST_F(SuiteTest, EveryWitnessPassesTheCheckAgain) {
  for (const SuiteProblem& s : default_suite()) {
    ASSERT_TRUE(s.check.ok) << s.name << ": " << s.check.message;
    // Checked again from the problem alone, not the generator's report.
    const WitnessCheck again = check_witness(s.problem, s.witness);
    EXPECT_TRUE(again.ok) << s.name << ": " << again.message;
    EXPECT_GT(again.points, 100) << s.name;
    // A passage needs a turn into its attitude; a random map's path may need none.
    if (s.family != "map") EXPECT_GE(again.turns, 1) << s.name;
    EXPECT_GE(again.min_spare, 0.0) << s.name;
    EXPECT_NEAR(again.margin, s.problem.settings.safety_margin + 0.005, 1e-12);
  }
}

TEST_F(SuiteTest, LabelsAreInNameAndDescriptionAndMeanWhatTheySay) {
  std::map<std::string, std::set<std::string>> labels;
  for (const SuiteProblem& s : default_suite()) {
    labels[s.family].insert(s.label);
    EXPECT_TRUE(contains(s.name, s.family + "-s1-")) << s.name;
    EXPECT_TRUE(contains(s.name, s.label)) << s.name;
    EXPECT_EQ(s.description.rfind(s.family + ", " + s.label + ":", 0), 0u) << s.description;
    for (const char* part : {"Feasible:", "witness verified", " deg"})
      EXPECT_TRUE(contains(s.description, part)) << part << " in " << s.description;
    if (!is_constructed(s.family)) {
      EXPECT_EQ(s.label.rfind("d", 0), 0u) << s.name;
      continue;
    }
    EXPECT_TRUE(contains(s.description, " m wide (spare ")) << s.description;
    // very_tight: 2 to 4 cm beyond thinnest extent + 2 x margin, so at most 2 cm a side:
    // with 2.1 cm more margin the same witness must fail.
    if (s.label == "very_tight") {
      const WitnessCheck tighter = check_witness(s.problem, s.witness, 0.021);
      EXPECT_FALSE(tighter.ok) << s.name << " is not very tight: " << tighter.message;
    }
  }
  for (const std::string& f : suite_families()) {
    if (!is_constructed(f)) continue;
    EXPECT_EQ(labels[f], (std::set<std::string>{"generous", "tight", "very_tight"})) << f;
  }
}

TEST_F(SuiteTest, FloorHolesStandTheBodyOnEdge) {
  int pitched = 0;
  for (const SuiteProblem& s : default_suite()) {
    if (s.family != "floor_hole") continue;
    // The passage attitude (the pose after the first turn) puts body x vertical.
    const Mat3 R = rotation_matrix(s.witness.poses[2].attitude);
    EXPECT_NEAR(std::abs(R(2, 0)), 1.0, 1e-9) << s.name;
    // Start and goal on either side of the floor: more than a body's diameter apart in z.
    EXPECT_GT(std::abs(s.problem.goal.position.z() - s.problem.start.position.z()), 1.4) << s.name;
    pitched += contains(s.description, "pitch -90.0") || contains(s.description, "pitch 90.0");
  }
  EXPECT_EQ(pitched, 12);
}

TEST_F(SuiteTest, SameArgumentsSameProblems) {
  const auto a = make_hard_suite({"slot", "floor_hole", "tilted_window"}, 7, 6);
  const auto b = make_hard_suite({"tilted_window", "slot", "floor_hole"}, 7, 6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].description, b[i].description);
  }
  // Another seed draws other problems.
  const auto c = make_hard_suite({"slot"}, 8, 2);
  EXPECT_NE(c[0].description, a[0].description);
}

TEST_F(SuiteTest, SharesGoToFloorHoleFirst) {
  EXPECT_EQ(suite_shares(suite_families(), 60), (std::vector<int>{12, 12, 12, 12, 12}));
  EXPECT_EQ(suite_shares(suite_families(), 62), (std::vector<int>{13, 12, 13, 12, 12}));
  EXPECT_EQ(suite_shares({"slot", "floor_hole"}, 5), (std::vector<int>{2, 3}));
  EXPECT_THROW(make_hard_suite(suite_families(), 1, 0), SuiteError);
  EXPECT_THROW(parse_suite_families("slot,nope"), SuiteError);
  EXPECT_EQ(parse_suite_families("map,slot"), (std::vector<std::string>{"slot", "map"}));
}

// ---------------------------------------------------------------- the check can fail

TEST_F(SuiteTest, CheckAcceptsASlotJustWideEnough) {
  // Thinnest extent 0.35 m + 2 x 0.03 m margin + 2 x 5 mm of the check, and 5 mm over.
  const SuiteProblem s = make_fixed_slot(0.35 + 0.06 + 0.01 + 0.005, 1.3, 30);
  EXPECT_TRUE(s.check.ok) << s.check.message;
  EXPECT_NEAR(s.check.min_spare, 0.0025, 1e-6);
}

TEST_F(SuiteTest, CheckRefusesASlotTooNarrow) {
  try {
    make_fixed_slot(0.35 + 0.06 + 0.01 - 0.004, 1.3, 30);
    FAIL() << "a slot 4 mm too narrow was accepted";
  } catch (const SuiteError& e) {
    EXPECT_TRUE(contains(e.what(), "refused")) << e.what();
    EXPECT_TRUE(contains(e.what(), "outside corridor[1]")) << e.what();
  }
  // Too short along the slot is as bad as too narrow across it.
  EXPECT_THROW(make_fixed_slot(0.6, 1.0 + 0.06 + 0.005, 60), SuiteError);
}

TEST_F(SuiteTest, CheckRefusesFreeBoxesTooSmallToTurnIn) {
  // The circumscribed sphere (0.729 m) + 0.035 m does not fit in a box 0.75 m to each side.
  try {
    make_fixed_slot(0.6, 1.3, 0, 0.75);
    FAIL() << "a box too small to turn in was accepted";
  } catch (const SuiteError& e) {
    EXPECT_TRUE(contains(e.what(), "circumscribed sphere")) << e.what();
  }
  EXPECT_NO_THROW(make_fixed_slot(0.6, 1.3, 0, 0.80));
}

TEST_F(SuiteTest, CheckRefusesAWitnessOffItsPath) {
  const SuiteProblem& s = default_suite().front();  // a slot
  ASSERT_EQ(s.family, "slot");
  // Shift the path through the slot across it, by more than the spare a side.
  Witness moved = s.witness;
  const Mat3 R = rotation_matrix(moved.poses[2].attitude);
  for (int i : {2, 3}) moved.poses[i].position += 0.3 * R.col(2);
  moved.poses[1].position = moved.poses[2].position;
  const WitnessCheck c = check_witness(s.problem, moved);
  EXPECT_FALSE(c.ok);
  EXPECT_TRUE(contains(c.message, "corridor[")) << c.message;
  // A witness that skips the rotation fails too (level through a vertical slot).
  Witness unturned = s.witness;
  unturned.poses[2].attitude = unturned.poses[1].attitude;
  unturned.poses[3].attitude = unturned.poses[1].attitude;
  EXPECT_FALSE(check_witness(s.problem, unturned).ok);
  // A witness that moves and turns at once is no witness.
  Witness both = s.witness;
  both.poses[2].position += Vec3(0.01, 0, 0);
  EXPECT_FALSE(check_witness(s.problem, both).ok);
}

// ---------------------------------------------------------------- the program

class SuiteCommandTest : public SuiteTest {
 protected:
  void SetUp() override {
    SuiteTest::SetUp();
    ASSERT_TRUE(fs::exists(testing::omnitraj_binary())) << testing::omnitraj_binary();
  }
};

TEST_F(SuiteCommandTest, DefaultSuiteIsWrittenReadsBackAndRepeatsByteForByte) {
  TempDir io, dir;
  const std::string a = dir.file("a"), b = dir.file("b");
  const CliRun ra = run_omnitraj(io, "suite --out " + shell_quote(a));
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  const CliRun rb = run_omnitraj(io, "suite --out " + shell_quote(b) + " --seed 1 --count 60");
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  EXPECT_TRUE(contains(ra.out, "omnitraj suite: 60 problems")) << ra.out;

  const std::vector<std::string> files = json_files(a);
  ASSERT_EQ(files.size(), 60u);
  ASSERT_EQ(json_files(b), files);
  std::set<std::string> expected;
  for (const SuiteProblem& s : default_suite()) expected.insert(s.name + ".json");
  EXPECT_EQ(std::set<std::string>(files.begin(), files.end()), expected);

  std::map<std::string, int> per_family;
  for (const std::string& f : files) {
    const std::string pa = (fs::path(a) / f).string();
    EXPECT_EQ(slurp(pa), slurp((fs::path(b) / f).string())) << f << " differs between runs";
    // One line per problem: name and path.
    EXPECT_TRUE(contains(ra.out, f.substr(0, f.size() - 5) + " " + pa + "\n")) << f;
    const json j = testing::read_json(pa);
    const std::string name = j.at("name");
    EXPECT_EQ(name + ".json", f);
    const std::string description = j.at("description");
    EXPECT_TRUE(contains(description, "witness verified")) << f;
    ++per_family[name.substr(0, name.find('-'))];
    ProblemSpec spec;
    ASSERT_NO_THROW(spec = read_problem_file(pa)) << f;
    EXPECT_NO_THROW(Planner planner(spec)) << f;
    // The witness holds for the problem as the file states it, too.
    const auto made = std::find_if(default_suite().begin(), default_suite().end(),
                                   [&](const SuiteProblem& s) { return s.name == name; });
    ASSERT_NE(made, default_suite().end()) << name;
    const WitnessCheck again = check_witness(spec, made->witness);
    EXPECT_TRUE(again.ok) << f << ": " << again.message;
  }
  for (const std::string& fam : suite_families()) EXPECT_GE(per_family[fam], 12) << fam;
}

TEST_F(SuiteCommandTest, FamiliesCountAndReplacingExistingFiles) {
  TempDir io, dir;
  const std::string out = dir.file("nested/suite");
  const CliRun r1 =
      run_omnitraj(io, "suite --out " + shell_quote(out) + " --family slot,floor_hole --count 5");
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const std::vector<std::string> files = json_files(out);
  ASSERT_EQ(files.size(), 5u);
  EXPECT_EQ(std::count_if(files.begin(), files.end(),
                          [](const std::string& f) { return f.rfind("floor_hole-", 0) == 0; }),
            3);
  const std::string victim = (fs::path(out) / files.front()).string();
  const std::string original = slurp(victim);
  { std::ofstream(victim, std::ios::binary) << "stale"; }
  const CliRun r2 =
      run_omnitraj(io, "suite --out " + shell_quote(out) + " --family floor_hole,slot --count 5");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(slurp(victim), original);
  EXPECT_EQ(json_files(out), files);
}

TEST_F(SuiteCommandTest, BadOptionsExitTwoAndWriteNothing) {
  TempDir io, dir;
  const std::string out = dir.file("out");
  struct Bad {
    std::string args, names;
  };
  const std::vector<Bad> bad = {
      {"--family nope", "--family"},
      {"--family slot,,map", "--family"},
      {"--count 0", "--count"},
      {"--count -3", "--count"},
      {"--count many", "--count"},
  };
  for (const Bad& b : bad) {
    const CliRun r = run_omnitraj(io, "suite --out " + shell_quote(out) + " " + b.args);
    EXPECT_EQ(r.exit_code, 2) << b.args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, b.names)) << b.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << b.args;
  }
  const CliRun unknown = run_omnitraj(io, "suite --out " + shell_quote(out) + " --family nope");
  for (const std::string& f : suite_families())
    EXPECT_TRUE(contains(unknown.err, f)) << "the message lists " << f << ": " << unknown.err;
  // --out names a file.
  const std::string file = dir.file("a_file");
  { std::ofstream(file) << "keep"; }
  const CliRun r = run_omnitraj(io, "suite --out " + shell_quote(file) + " --count 1");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--out")) << r.err;
  EXPECT_EQ(slurp(file), "keep");
  // --out is required.
  EXPECT_EQ(run_omnitraj(io, "suite --count 1").exit_code, 2);
}

// A few small ones are planned with lbfgs to see that the suite's problems are solvable by the
// current planner: the first (generous) slot and tilted window, and the map problem with the
// fewest polytopes. tools/run_suite.sh measures the whole suite (docs/suite.md).
TEST_F(SuiteCommandTest, AFewSmallProblemsPlanVerified) {
  TempDir io, dir;
  const std::string out = dir.file("suite");
  const CliRun r = run_omnitraj(io, "suite --out " + shell_quote(out) +
                                        " --family slot,tilted_window,map --count 6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> chosen = {"slot-s1-00-generous.json",
                                     "tilted_window-s1-00-generous.json"};
  std::string smallest_map;
  std::size_t fewest = 1000;
  for (const std::string& f : json_files(out)) {
    if (f.rfind("map-", 0) != 0) continue;
    const std::size_t n = testing::read_json((fs::path(out) / f).string()).at("corridor").size();
    if (n < fewest) fewest = n, smallest_map = f;
  }
  ASSERT_FALSE(smallest_map.empty());
  chosen.push_back(smallest_map);
  for (const std::string& f : chosen) {
    const std::string traj = dir.file(f + ".traj.json");
    const CliRun p = run_omnitraj(io, "plan " + shell_quote((fs::path(out) / f).string()) +
                                          " -o " + shell_quote(traj) + " --solver lbfgs");
    EXPECT_EQ(p.exit_code, 0) << f << " not verified:\n" << p.out << p.err;
  }
}

}  // namespace
}  // namespace omnitraj
