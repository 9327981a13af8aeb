// The command line as users and scripts see it (/work/shared/interface.md): help, `list` and
// `list --json`, the examples, the file settings and their overrides, and bad input: exit 2,
// one line on stderr naming the file and the field, and an existing output file left exactly
// as it was (same bytes, same inode, same modification time, nothing else in its folder).
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "problem/scenarios.hpp"
#include "io/problem_writer.hpp"
#include "support/optional_solvers.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

using testing::TempDir;

namespace fs = std::filesystem;
using nlohmann::json;

// ---------------------------------------------------------------- running the binary

using testing::CliRun;
using testing::omnitraj_binary;
using testing::slurp;
std::string quote(const std::string& s) { return testing::shell_quote(s); }
fs::path source_dir() { return testing::source_dir(); }

void put(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Runs `omnitraj <args>`; stdout and stderr go to files in their own folder, so that the
// folder of the files under test holds only what the program writes.
CliRun run_omnitraj(const std::string& args) {
  TempDir io;
  return testing::run_omnitraj(io, args);
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(omnitraj_binary()))
        << omnitraj_binary() << " not found: build the omnitraj_cli target or set OMNITRAJ_BIN_DIR";
  }
};

// ---------------------------------------------------------------- help and list

TEST_F(CliTest, HelpNamesTheCommands) {
  const CliRun r = run_omnitraj("--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* word : {"plan", "list", "demo"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
}

TEST_F(CliTest, PlanHelpNamesItsOptions) {
  const CliRun r = run_omnitraj("plan --help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* word : {"--output", "--solver", "--attitude-map", "--sample-dt"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
}

TEST_F(CliTest, DemoHelpNamesItsOptions) {
  const CliRun r = run_omnitraj("demo --help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* word : {"--out", "--scenario"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
}

TEST_F(CliTest, NoOrUnknownCommandIsBadInput) {
  EXPECT_EQ(run_omnitraj("").exit_code, 2);
  EXPECT_EQ(run_omnitraj("no_such_command").exit_code, 2);
  EXPECT_EQ(run_omnitraj("plan --no-such-option x.json -o y.json").exit_code, 2);
}

const std::vector<std::string> kMaps = {"stereographic", "euler_zyx", "lie_algebra"};
const std::vector<std::string> kPenalties = {"velocity", "acceleration", "angular_velocity",
                                             "corridor"};

TEST_F(CliTest, ListJsonHasEveryBuiltIn) {
  const CliRun r = run_omnitraj("list --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j;
  ASSERT_NO_THROW(j = json::parse(r.out)) << r.out;
  auto names = [&](const char* key) {
    std::set<std::string> n;
    EXPECT_TRUE(j.contains(key) && j[key].is_array()) << key;
    if (!j.contains(key) || !j[key].is_array()) return n;
    for (const json& e : j[key]) {
      EXPECT_TRUE(e.is_object() && e.contains("name") && e["name"].is_string()) << e.dump();
      EXPECT_TRUE(e.contains("description") && e["description"].is_string()) << e.dump();
      if (!e.contains("name") || !e["name"].is_string()) continue;
      EXPECT_FALSE(e.value("description", std::string()).empty()) << e.dump();
      EXPECT_TRUE(n.insert(e["name"].get<std::string>()).second) << "duplicate " << e.dump();
    }
    return n;
  };
  const auto penalties = names("penalties"), maps = names("attitude_maps"),
             solvers = names("solvers");
  for (const auto& p : kPenalties) EXPECT_EQ(penalties.count(p), 1u) << p;
  for (const auto& m : kMaps) EXPECT_EQ(maps.count(m), 1u) << m;
  EXPECT_EQ(solvers.count("lbfgs"), 1u);

  // The text listing names the same entries.
  const CliRun text = run_omnitraj("list");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  for (const auto* set : {&penalties, &maps, &solvers})
    for (const auto& name : *set) EXPECT_NE(text.out.find(name), std::string::npos) << name;
}

// What the program says it was built with (the optional libraries, OMNITRAJ_WITH_*) agrees
// with what it has: --version and list name the same libraries, a solver this build left out
// is refused by name with exit 2 and what it takes, and so are the study commands without
// SQLite.
TEST_F(CliTest, VersionAndListSayWhatWasBuiltIn) {
  const CliRun version = run_omnitraj("--version");
  ASSERT_EQ(version.exit_code, 0) << version.err;
  const CliRun list = run_omnitraj("list --json");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  const json j = json::parse(list.out);
  ASSERT_TRUE(j.contains("built_with") && j["built_with"].is_object()) << list.out;
  ASSERT_TRUE(j.contains("without") && j["without"].is_array()) << list.out;
  EXPECT_EQ(j["built_with"].size() + j["without"].size(), 5u) << list.out;
  const CliRun text = run_omnitraj("list");
  for (const auto& [name, v] : j["built_with"].items()) {
    const std::string with = name + " " + v.get<std::string>();
    EXPECT_NE(version.out.find(with), std::string::npos) << with << "\n" << version.out;
    EXPECT_NE(text.out.find(with), std::string::npos) << with << "\n" << text.out;
  }
  std::string without;
  for (const json& name : j["without"])
    without += (without.empty() ? "" : ", ") + name.get<std::string>();
  if (!without.empty()) {
    EXPECT_NE(version.out.find("without: " + without + "\n"), std::string::npos) << version.out;
  } else {
    EXPECT_EQ(version.out.find("without"), std::string::npos) << version.out;
  }

  TempDir dir;
  const std::string slot = quote((source_dir() / "examples" / "slot.json").string());
  for (const json& e : j["solvers_not_built_in"]) {
    const std::string name = e["name"];
    EXPECT_EQ(text.out.find("  " + name + " "), std::string::npos) << name << " is listed";
    const CliRun plan = run_omnitraj("plan " + slot + " --solver " + name + " -q -o " +
                                     quote(dir.file("t.json")));
    EXPECT_EQ(plan.exit_code, 2) << name;
    EXPECT_NE(plan.err.find("not built in"), std::string::npos) << plan.err;
    EXPECT_NE(plan.err.find(e["what_it_takes"].get<std::string>()), std::string::npos) << plan.err;
  }
  const CliRun study = run_omnitraj("study " + quote(dir.file("absent.json")));
  EXPECT_EQ(study.exit_code, 2);
  if (j["built_with"].contains("sqlite")) {
    EXPECT_NE(study.err.find("absent.json"), std::string::npos) << study.err;
  } else {
    EXPECT_NE(study.err.find("the study commands are not built in"), std::string::npos) << study.err;
    EXPECT_NE(study.err.find("-DOMNITRAJ_WITH_SQLITE=ON"), std::string::npos) << study.err;
  }
  // The SE(3) front end without OMPL: refused before anything is read or written.
  if (!j["built_with"].contains("ompl")) {
    for (const char* f : {"se3", "auto"}) {
      const CliRun corridor = run_omnitraj("corridor " + quote(dir.file("absent.json")) + " -o " +
                                           quote(dir.file("p.json")) + " --front-end " + f);
      EXPECT_EQ(corridor.exit_code, 2) << f;
      EXPECT_NE(corridor.err.find("--front-end"), std::string::npos) << corridor.err;
      EXPECT_NE(corridor.err.find("-DOMNITRAJ_WITH_OMPL=ON"), std::string::npos) << corridor.err;
      EXPECT_FALSE(fs::exists(dir.file("p.json")));
    }
  }
}

// ---------------------------------------------------------------- examples and settings

// examples/SCENARIO.json are the built-in scenarios exactly (regenerate them with
// `omnitraj demo --scenario X --out DIR` when a scenario changes), and each plans to exit 0.
TEST_F(CliTest, ExamplesAreTheScenariosAndPlan) {
  for (const std::string name : scenario_names()) {
    const fs::path path = source_dir() / "examples" / (name + ".json");
    ASSERT_TRUE(fs::exists(path)) << path;
    json j;
    ASSERT_NO_THROW(j = json::parse(slurp(path.string()))) << path;
    EXPECT_EQ(j, problem_to_json(scenario(name))) << path << " differs from the built-in scenario";
    TempDir dir;
    const CliRun r =
        run_omnitraj("plan " + quote(path.string()) + " -o " + quote(dir.file("t.json")) + " -q");
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << "-q printed: " << r.out;
    ASSERT_TRUE(fs::exists(dir.file("t.json"))) << name;
    const json t = json::parse(slurp(dir.file("t.json")));
    EXPECT_EQ(t["format"], "omnitraj-trajectory/1");
    EXPECT_EQ(t["verified"], true) << name;
  }
}

// examples/slot_tilt_rotor.json (the slot on the tilt-rotor preset with a 0.5 rad/s tilt rate
// limit and the rotor terms) plans verified, its samples carry the rotors' tilt rates within
// the check's 5 %, and `check` passes every term's gradient, tilt_rate's among them.
TEST_F(CliTest, TheTiltRotorExamplePlansWithinItsTiltRateAndChecks) {
  const fs::path path = source_dir() / "examples" / "slot_tilt_rotor.json";
  TempDir dir;
  const CliRun r = run_omnitraj("plan " + quote(path.string()) + " -o " + quote(dir.file("t.json")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tilt_rate"), std::string::npos) << r.out;
  const json t = json::parse(slurp(dir.file("t.json")));
  EXPECT_EQ(t["verified"], true);
  EXPECT_EQ(t["rotor_limits"]["tilt_rate_limit"], 0.5);
  double worst = 0.0;
  for (const json& s : t["samples"])
    for (const json& rate : s["rotor_tilt_rate"]) worst = std::max(worst, std::abs(rate.get<double>()));
  EXPECT_GT(worst, 0.4) << "the limit should bind";
  EXPECT_LE(worst, 0.5 * 1.05);
  const CliRun c = run_omnitraj("check " + quote(path.string()));
  EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
  EXPECT_NE(c.out.find("tilt_rate                ok"), std::string::npos) << c.out;
}

// settings.attitude_map and settings.solver in the file are used; the flags override them.
TEST_F(CliTest, FileSettingsAndOverrides) {
  TempDir dir;
  json p = problem_to_json(open_space_problem());
  p["settings"]["attitude_map"] = "lie_algebra";
  put(dir.file("p.json"), p.dump());
  const std::string base = "plan " + quote(dir.file("p.json")) + " -q -o " + quote(dir.file("t.json"));

  CliRun r = run_omnitraj(base);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json t = json::parse(slurp(dir.file("t.json")));
  EXPECT_EQ(t["attitude_map"], "lie_algebra");
  EXPECT_EQ(t["solver"], "lbfgs");

  r = run_omnitraj(base + " --attitude-map euler_zyx --solver lbfgs");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  t = json::parse(slurp(dir.file("t.json")));
  EXPECT_EQ(t["attitude_map"], "euler_zyx");
}

// A solver that takes constraints gets the hard-constrained form through `plan` too, not the
// penalty objective (its message says how many constraints it saw).
TEST_F(CliTest, PlanGivesConstrainedSolversTheConstraints) {
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("ipopt_constrained");
  TempDir dir;
  json p = problem_to_json(open_space_problem());
  p["settings"]["samples_per_piece"] = 2;
  p["settings"]["max_iterations"] = 3;
  put(dir.file("p.json"), p.dump());
  // (nlopt_slsqp_constrained takes the same path; after 3 iterations its point can stand for a
  // flight of hours, whose 0.01 s samples fill a large file, so it is left to
  // constrained_test.)
  for (const char* solver : {"ipopt_constrained"}) {
    const CliRun r = run_omnitraj("plan " + quote(dir.file("p.json")) + " -q --solver " + solver +
                                  " -o " + quote(dir.file("t.json")));
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << solver << ": " << r.err;
    const json t = json::parse(slurp(dir.file("t.json")));
    EXPECT_EQ(t["solver"], solver);
    const std::string message = t["message"].get<std::string>();
    EXPECT_NE(message.find("constraints"), std::string::npos) << solver << ": " << message;
    EXPECT_EQ(message.find("no constraints"), std::string::npos) << solver << ": " << message;
  }
}

// ---------------------------------------------------------------- bad input

struct BadInput {
  std::string name;
  std::function<void(json&)> edit;  // applied to a valid problem (the slot) ...
  std::string raw;                  // ... or, when non-empty, the file's whole text
  std::string args;                 // extra arguments
  std::string field;                // must appear in the message
  bool names_problem_file = true;   // the message names the problem file
  bool one_line = true;             // the message is a single line
};

// Replaces the third polytope by one beyond the slot's far end (x >= 7 > 6.6).
void move_far_box(json& p) {
  p["corridor"][2] = {{"A", {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}},
                      {"b", {10, -7, 2, 2, 3, 0}}};
}

std::vector<BadInput> bad_inputs() {
  std::vector<BadInput> v;
  auto add = [&](std::string name, std::function<void(json&)> edit, std::string field) {
    BadInput b;
    b.name = std::move(name), b.edit = std::move(edit), b.field = std::move(field);
    v.push_back(b);
  };
  auto flag = [&](std::string name, std::string args, std::string field, bool one_line = true) {
    BadInput b;
    b.name = std::move(name), b.args = std::move(args), b.field = std::move(field);
    b.names_problem_file = false, b.one_line = one_line;
    v.push_back(b);
  };
  {
    BadInput b;
    b.name = "malformed_json";
    b.raw = "{\"format\": \"omnitraj-problem/1\", \"vehicle\": ";
    b.field = "line 1";
    v.push_back(b);
  }
  add("missing_corridor", [](json& p) { p.erase("corridor"); }, "corridor");
  add("a_b_mismatch", [](json& p) { p["corridor"][1]["b"].erase(5); }, "corridor[1].b");
  add("non_overlapping_polytopes", move_far_box, "corridor[2]");
  add("start_outside_corridor", [](json& p) { p["start"]["position"] = {-5.0, 0.0, 1.5}; },
      "start.position");
  add("goal_outside_corridor", [](json& p) { p["goal"]["position"] = {20.0, 0.0, 1.5}; },
      "goal.position");
  // The centre is inside the first box (x >= -1) but the 1 m long body reaches x = -1.3.
  add("body_does_not_fit_at_start",
      [](json& p) { p["start"]["position"] = {-0.8, 0.0, 1.5}; }, "start");
  add("unknown_solver_in_file", [](json& p) { p["settings"]["solver"] = "no_such_solver"; },
      "settings.solver");
  add("unknown_map_in_file", [](json& p) { p["settings"]["attitude_map"] = "no_such_map"; },
      "settings.attitude_map");
  add("unknown_penalty", [](json& p) { p["penalties"][1]["type"] = "no_such_penalty"; },
      "penalties[1].type");
  add("order_7", [](json& p) { p["settings"]["order"] = 7; }, "settings.order");
  add("zero_quaternion", [](json& p) { p["start"]["attitude"] = {0.0, 0.0, 0.0, 0.0}; },
      "start.attitude");
  flag("unknown_solver_flag", "--solver no_such_solver", "--solver");
  flag("unknown_map_flag", "--attitude-map no_such_map", "--attitude-map");
  flag("sample_dt_zero", "--sample-dt 0", "--sample-dt");
  flag("sample_dt_negative", "--sample-dt -0.01", "--sample-dt");
  flag("sample_dt_nan", "--sample-dt nan", "--sample-dt");
  flag("sample_dt_huge", "--sample-dt 1e6", "--sample-dt");
  // Not a number: CLI11's own usage message, which adds a "Run with --help" line.
  flag("sample_dt_not_a_number", "--sample-dt abc", "--sample-dt", false);
  return v;
}

struct FileStamp {
  std::string bytes;
  ino_t inode = 0;
  struct timespec mtime {};
};

FileStamp stamp(const std::string& path) {
  FileStamp s;
  s.bytes = slurp(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) s.inode = st.st_ino, s.mtime = st.st_mtim;
  return s;
}

// The message: on one line (if so promised), naming the field and the file.
void expect_one_clear_message(const CliRun& r, const std::string& file, const BadInput& b) {
  EXPECT_FALSE(r.err.empty()) << b.name;
  if (b.one_line) {
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << b.name << ": " << r.err;
    EXPECT_EQ(r.err.back(), '\n') << b.name;
  }
  EXPECT_NE(r.err.find(b.field), std::string::npos) << b.name << ": " << r.err;
  if (b.names_problem_file) EXPECT_NE(r.err.find(file), std::string::npos) << b.name << ": " << r.err;
}

TEST_F(CliTest, BadInputExitsTwoAndLeavesTheOutputUntouched) {
  for (const BadInput& b : bad_inputs()) {
    SCOPED_TRACE(b.name);
    TempDir dir;
    const std::string problem = dir.file("problem.json"), out = dir.file("out.json");
    if (!b.raw.empty()) {
      put(problem, b.raw);
    } else {
      json p = problem_to_json(slot_problem());
      if (b.edit) b.edit(p);
      put(problem, p.dump(1));
    }
    put(out, "an earlier trajectory\n");
    const FileStamp before = stamp(out);
    const auto entries = dir.entries();

    const CliRun r = run_omnitraj("plan " + quote(problem) + " -o " + quote(out) + " " + b.args);
    EXPECT_EQ(r.exit_code, 2) << b.name << "\n" << r.out << r.err;
    expect_one_clear_message(r, problem, b);
    const FileStamp after = stamp(out);
    EXPECT_EQ(after.bytes, before.bytes) << b.name;
    EXPECT_EQ(after.inode, before.inode) << b.name << ": the output file was replaced";
    EXPECT_TRUE(after.mtime.tv_sec == before.mtime.tv_sec &&
                after.mtime.tv_nsec == before.mtime.tv_nsec)
        << b.name << ": the output file was touched";
    EXPECT_EQ(dir.entries(), entries) << b.name << ": something else was written";
  }
}

// Bad output paths and a missing problem file: exit 2, a message naming what is wrong, and
// nothing created.
TEST_F(CliTest, BadPathsExitTwoAndCreateNothing) {
  TempDir dir;
  const std::string problem = dir.file("problem.json");
  put(problem, problem_to_json(slot_problem()).dump());
  const auto entries = dir.entries();

  const std::string missing_dir = dir.file("no_such_dir") + "/t.json";
  CliRun r = run_omnitraj("plan " + quote(problem) + " -o " + quote(missing_dir));
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no_such_dir"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.file("no_such_dir")));

  r = run_omnitraj("plan " + quote(problem) + " -o " + quote(dir.file("")));  // a directory
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;

  const std::string absent = dir.file("absent.json");
  r = run_omnitraj("plan " + quote(absent) + " -o " + quote(dir.file("t.json")));
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(absent), std::string::npos) << r.err;

  r = run_omnitraj("plan " + quote(problem));  // no -o
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;

  EXPECT_EQ(dir.entries(), entries);
}

TEST_F(CliTest, DemoWithUnknownScenarioIsBadInput) {
  TempDir dir;
  const CliRun r = run_omnitraj("demo --scenario no_such --out " + quote(dir.file("d")));
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--scenario"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.file("d")));
}

}  // namespace
}  // namespace omnitraj
