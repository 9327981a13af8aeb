// `omnitraj bench` through the real binary on two small problems: the complete table, one JSON
// line and one CSV row per case with every field a row promises, repeats and their median,
// sweeps of a setting and of a penalty parameter, backend failures and a problem the planner
// rejects turned into rows instead of crashes, bad input refused with exit status 2 before
// any work, and (where matplotlib is installed) the plots from the JSON lines.
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/optional_solvers.hpp"

namespace omnitraj {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path binary() {
  if (const char* dir = std::getenv("OMNITRAJ_BIN_DIR"); dir && *dir) return fs::path(dir) / "omnitraj";
  return fs::read_symlink("/proc/self/exe").parent_path() / "omnitraj";
}

fs::path source_dir() {
  if (const char* dir = std::getenv("OMNITRAJ_SOURCE_DIR"); dir && *dir) return dir;
  return fs::path(__FILE__).parent_path().parent_path();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

struct Result {
  int code = -1;
  std::string out, err;
};

class BenchCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(binary())) << binary() << " not found: build omnitraj_cli";
    std::string pattern = (fs::temp_directory_path() / "omnitraj_bench_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
    for (const char* name : {"open_space", "slot"})
      fs::copy_file(source_dir() / "examples" / (std::string(name) + ".json"),
                    dir_ / (std::string(name) + ".json"));
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  Result run(const std::string& args) {
    const std::string out = (dir_ / "stdout.txt").string(), err = (dir_ / "stderr.txt").string();
    const std::string cmd = quote(binary().string()) + " " + args + " >" + quote(out) + " 2>" + quote(err);
    const int status = std::system(cmd.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string problems() const { return quote(file("open_space.json")) + " " + quote(file("slot.json")); }

  std::vector<json> rows(const std::string& jsonl) const {
    std::vector<json> out;
    for (const auto& line : lines_of(slurp(jsonl))) out.push_back(json::parse(line));
    return out;
  }

  fs::path dir_;
};

const std::set<std::string> kStatuses = {"converged", "max_iterations", "time_limit",
                                         "line_search_failed", "stopped", "non_finite",
                                         "failed", "error"};

TEST_F(BenchCommand, TwoProblemsGiveTheCompleteTableRowsAndCsv) {
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("nlopt_slsqp_constrained");
  const Result r = run("bench " + problems() +
                       " --solvers lbfgs,nlopt_slsqp_constrained --attitude-maps "
                       "stereographic,lie_algebra --set samples_per_piece=3,4 --set time_limit=0.5"
                       " --jsonl " + quote(file("rows.jsonl")) + " --csv " + quote(file("rows.csv")));
  ASSERT_EQ(r.code, 0) << r.err;

  // Table: a header and one line per solver / map / setting combination, each over 2 problems.
  const auto table = lines_of(r.out);
  ASSERT_EQ(table.size(), 1u + 2 * 2 * 2 + 1) << r.out;  // header, rows, the target's note
  EXPECT_NE(table.back().find("within 1 %"), std::string::npos) << table.back();
  for (const char* h : {"solver", "attitude map", "settings", "runs", "verified", "median ms",
                        "ms/piece", "median cost", "x lbfgs", "reached", "ms to tgt",
                        "tgt x lbfgs"})
    EXPECT_NE(table[0].find(h), std::string::npos) << h;
  for (const char* solver : {"lbfgs", "nlopt_slsqp_constrained"})
    for (const char* map : {"stereographic", "lie_algebra"})
      for (const char* setting : {"samples_per_piece=3 time_limit=0.5", "samples_per_piece=4 time_limit=0.5"}) {
        const auto line = std::find_if(table.begin() + 1, table.end(), [&](const std::string& l) {
          std::istringstream in(l);
          std::string s, m;
          in >> s >> m;
          return s == solver && m == map && l.find(setting) != std::string::npos;
        });
        ASSERT_NE(line, table.end()) << solver << " " << map << " " << setting << "\n" << r.out;
        if (std::string(solver) == "lbfgs") {
          EXPECT_NE(line->find("2/2 100%"), std::string::npos) << *line;
          EXPECT_NE(line->find("1.00"), std::string::npos) << *line;  // ratio to itself
        }
      }

  // One progress line per run, numbered.
  int progress = 0;
  for (const auto& l : lines_of(r.err)) progress += l.rfind("[", 0) == 0 ? 1 : 0;
  EXPECT_EQ(progress, 16) << r.err;

  // JSON lines: every field a row promises.
  const auto js = rows(file("rows.jsonl"));
  ASSERT_EQ(js.size(), 16u);
  std::set<std::string> problems_seen;
  for (const json& j : js) {
    for (const char* key : {"problem", "solver", "attitude_map", "settings", "status", "verified",
                            "iterations", "evaluations", "solve_time_ms", "pieces", "cost",
                            "cost_parts", "duration", "max_violation", "form", "message",
                            "target_cost", "time_to_target_ms"})
      ASSERT_TRUE(j.contains(key)) << key << " missing in " << j.dump();
    problems_seen.insert(j["problem"].get<std::string>());
    EXPECT_TRUE(kStatuses.count(j["status"].get<std::string>())) << j["status"];
    EXPECT_TRUE(j["verified"].is_boolean());
    EXPECT_TRUE(j["settings"].contains("samples_per_piece"));
    EXPECT_TRUE(j["settings"].contains("time_limit"));
    EXPECT_GT(j["pieces"].get<int>(), 0);
    EXPECT_GE(j["solve_time_ms"].get<double>(), 0.0);
    ASSERT_TRUE(j["max_violation"].is_object());
    for (const char* term : {"velocity", "acceleration", "angular_velocity", "corridor"})
      EXPECT_TRUE(j["max_violation"].contains(term)) << term;
    for (const char* part : {"energy", "time", "corridor"})
      EXPECT_TRUE(j["cost_parts"].contains(part)) << part;
    const bool constrained = j["solver"] == "nlopt_slsqp_constrained";
    EXPECT_EQ(j["form"], constrained ? "constrained" : "penalty");
    EXPECT_EQ(j["constraints"].get<int>() > 0, constrained);
    // lbfgs plans both problems at any of these settings; a verified row is within the limits.
    if (j["solver"] == "lbfgs") {
      EXPECT_TRUE(j["verified"].get<bool>()) << j.dump();
      // The only penalty-form row of its group sets the target and reaches it by its end.
      EXPECT_NEAR(j["target_cost"].get<double>(), 1.01 * j["cost"].get<double>(), 1e-9);
      EXPECT_LE(j["time_to_target_ms"].get<double>(), j["solve_time_ms"].get<double>());
    } else {
      EXPECT_TRUE(j["time_to_target_ms"].is_null()) << "constrained form: " << j.dump();
    }
    if (j["verified"].get<bool>()) {
      EXPECT_LE(j["max_violation"]["corridor"].get<double>(), 0.01);
      EXPECT_TRUE(j["check_failures"].empty());
    }
  }
  EXPECT_EQ(problems_seen, (std::set<std::string>{"open_space", "slot"}));

  // CSV: a header and the same 16 rows, with the swept keys as columns.
  const auto csv = lines_of(slurp(file("rows.csv")));
  ASSERT_EQ(csv.size(), 17u);
  for (const char* col : {"problem", "solver", "attitude_map", "set:samples_per_piece",
                          "set:time_limit", "status", "verified", "solve_time_ms", "pieces",
                          "cost", "target_cost", "time_to_target_ms", "duration",
                          "max_violation_corridor"})
    EXPECT_NE(csv[0].find(col), std::string::npos) << col;
}

TEST_F(BenchCommand, RepeatsGiveTheMedianAndPenaltySweepsWork) {
  const Result r = run("bench " + quote(file("slot.json")) +
                       " --repeat 3 --set velocity.max=0.8,1.0 --set corridor.weight=1000 -q"
                       " --jsonl " + quote(file("rows.jsonl")));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // -q: no progress lines
  const auto js = rows(file("rows.jsonl"));
  ASSERT_EQ(js.size(), 2u);
  for (const json& j : js) {
    EXPECT_EQ(j["solver"], "lbfgs");  // the problem's own
    ASSERT_EQ(j["solve_times_ms"].size(), 3u);
    std::vector<double> t = j["solve_times_ms"].get<std::vector<double>>();
    std::sort(t.begin(), t.end());
    EXPECT_DOUBLE_EQ(j["solve_time_ms"].get<double>(), t[1]);
    EXPECT_TRUE(j["repeats_agree"].get<bool>());  // planning is deterministic
    EXPECT_EQ(j["settings"]["corridor.weight"], 1000);
  }
  EXPECT_EQ(js[0]["settings"]["velocity.max"], 0.8);
  EXPECT_EQ(js[1]["settings"]["velocity.max"], 1.0);
  // The faster limit gives the shorter trajectory: the sweep reached the penalty.
  EXPECT_LT(js[1]["duration"].get<double>(), js[0]["duration"].get<double>());
}

TEST_F(BenchCommand, FailuresBecomeRows) {
  // A problem the planner rejects (its start lies outside the corridor) and runs cut short
  // after one iteration (the feasibility loop off: each round would get its iteration anew):
  // every case still has its row, and the bench exits 0.
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("ipopt_constrained");
  json doc = json::parse(slurp(file("open_space.json")));
  doc["start"]["position"] = {100.0, 100.0, 100.0};
  std::ofstream(file("outside.json")) << doc.dump(1);
  const Result r = run("bench " + quote(file("outside.json")) + " " + quote(file("slot.json")) +
                       " --solvers lbfgs,ipopt_constrained --set max_iterations=1 --set samples_per_piece=3"
                       " --set feasibility_rounds=0"
                       " --jsonl " + quote(file("rows.jsonl")));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto js = rows(file("rows.jsonl"));
  ASSERT_EQ(js.size(), 4u);
  for (const json& j : js) {
    EXPECT_FALSE(j["message"].get<std::string>().empty()) << j.dump();
    if (j["problem"] == "outside") {
      EXPECT_EQ(j["status"], "error");
      EXPECT_FALSE(j["verified"].get<bool>());
    } else {
      EXPECT_EQ(j["status"], "max_iterations") << j.dump();
      EXPECT_LE(j["iterations"].get<int>(), 1);
    }
  }
  EXPECT_NE(r.out.find("0/"), std::string::npos) << r.out;  // the rejected problem counts
}

TEST_F(BenchCommand, BadInputIsRefusedBeforeAnyWork) {
  const std::string out = " --jsonl " + quote(file("rows.jsonl")) + " --csv " + quote(file("rows.csv"));
  struct Bad {
    std::string args, mentions;
  };
  const Bad cases[] = {
      {"--solvers lbfgs,no_such_solver", "--solvers"},
      {"--attitude-maps quaternion_dream", "--attitude-maps"},
      {"--set no_such_setting=1", "no_such_setting"},
      {"--set samples_per_piece=0", "samples_per_piece"},
      {"--set samples_per_piece", "--set"},
      {"--repeat 0", "--repeat"},
      {"--target-gap -0.1", "--target-gap"},
      {"--target-gap 2", "--target-gap"},
  };
  for (const Bad& b : cases) {
    const Result r = run("bench " + problems() + " " + b.args + out);
    EXPECT_EQ(r.code, 2) << b.args << "\n" << r.err;
    EXPECT_NE(r.err.find(b.mentions), std::string::npos) << b.args << "\n" << r.err;
    EXPECT_EQ(r.err.find("[1/"), std::string::npos) << "work was started: " << r.err;
    EXPECT_FALSE(fs::exists(file("rows.jsonl")));
    EXPECT_FALSE(fs::exists(file("rows.csv")));
  }
  const Result none = run("bench");
  EXPECT_EQ(none.code, 2) << none.err;
  const Result missing = run("bench " + quote(file("absent.json")));
  EXPECT_EQ(missing.code, 2) << missing.err;
  EXPECT_NE(missing.err.find("absent.json"), std::string::npos) << missing.err;
}

TEST_F(BenchCommand, PlotsFromTheJsonLines) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib (Debian: python3-matplotlib)";
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("nlopt_mma");
  const Result r = run("bench " + problems() +
                       " --solvers lbfgs,nlopt_mma --attitude-maps stereographic,euler_zyx -q"
                       " --set samples_per_piece=4,8 --jsonl " + quote(file("rows.jsonl")));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string cmd = "/usr/bin/python3 " + quote((source_dir() / "tools" / "plot_bench.py").string()) +
                          " " + quote(file("rows.jsonl")) + " -o " + quote(file("plots")) +
                          " >/dev/null 2>" + quote(file("plot.err"));
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(file("plot.err"));
  for (const char* png : {"time_per_piece.png", "success_rate.png", "cost_vs_time.png",
                          "time_to_target.png", "by_setting.png"}) {
    const fs::path p = dir_ / "plots" / png;
    ASSERT_TRUE(fs::exists(p)) << png;
    EXPECT_EQ(slurp(p).substr(1, 3), "PNG") << png;
  }
}

// bench feasibility: the loop off and on on suite problems. slot 0 (generous) verifies with
// the first solve, slot 2 (very tight) only with the loop (measured; tests/feasibility_test
// checks such cases one by one), so the summary lines count runs.
TEST_F(BenchCommand, FeasibilityCountsOffAndOnAndTheirTimeRatios) {
  const Result r = run("bench feasibility --family slot --count 3 --maps stereographic -q"
                       " --jsonl " + quote(file("rows.jsonl")));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto js = rows(file("rows.jsonl"));
  ASSERT_EQ(js.size(), 3u);
  int rescued = 0, first = 0, recertified = 0;
  for (const json& j : js) {
    EXPECT_EQ(j["attitude_map"], "stereographic");
    EXPECT_EQ(j["family"], "slot");
    EXPECT_TRUE(j["verified_on"].get<bool>()) << j.dump();
    EXPECT_TRUE(j["independent_ok_on"].get<bool>()) << j.dump();
    EXPECT_GT(j["ms_on"].get<double>(), 0.0);
    rescued += !j["verified_off"].get<bool>() && j["rounds"].get<int>() >= 2;
    first += j["verified_off"].get<bool>() && j["rounds"].get<int>() == 1;
    recertified += j["verified_off"].get<bool>() && j["rounds"].get<int>() > 1;
  }
  EXPECT_GE(rescued, 1) << r.out;
  // slot 0 verifies with the first solve; the loop may go on where the certificate finds a
  // violation between the check's samples (measured: it does here).
  EXPECT_GE(first + recertified, 1) << r.out;
  EXPECT_NE(r.out.find(fmt::format("refuted between samples by the certificate and "
                                   "re-solved: {} runs", recertified)),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("all            stereographic"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(fmt::format("verified by the first solve: {} runs", first)),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find(fmt::format("rescued by the loop: {} runs", rescued)), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("rejected by the independent check: 0"), std::string::npos) << r.out;
  for (const char* bad : {"--count 0", "--family nope", "--maps nope", "--repeats 0"}) {
    const Result b = run(std::string("bench feasibility ") + bad + " --jsonl " +
                         quote(file("bad.jsonl")));
    EXPECT_EQ(b.code, 2) << bad << ": " << b.err;
    EXPECT_NE(b.err.find(std::string(bad).substr(0, std::string(bad).find(' '))),
              std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(file("bad.jsonl"))) << bad;
  }
}

}  // namespace
}  // namespace omnitraj
