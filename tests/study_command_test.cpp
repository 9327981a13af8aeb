// `omnitraj study` through the real program: every run once, resumed after a kill or an
// interrupt, shards merged equal to one machine's run, and bad input refused with the file
// and field named (docs/studies.md).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "study/results_db.hpp"
#include "study/sqlite.hpp"
#include "support/limited_run.hpp"
#include "support/optional_solvers.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj::testing {
namespace {

using nlohmann::json;

// 4 suite problems x 2 maps x `repeats`: each run takes a few hundredths of a second (a second
// under the sanitizers). The time limit is far away so that every run ends by convergence or
// iteration count, never by the clock: the results must not depend on the machine's speed.
// Under the sanitizers (about 10 times slower) the runs are cut to 40 iterations and one round:
// the commands are the same, the outcomes mostly not verified, and the tests that need
// verified runs say so (Export).
json small_study(const std::string& name = "study-test", int repeats = 2, int count = 4,
                 bool full_runs = false) {
  json j = {{"format", "omnitraj-study/1"},
            {"name", name},
            {"problems", json::array({{{"suite", "slot,floor_hole"}, {"seed", 3}, {"count", count}}})},
            {"variants", {{"solvers", {"lbfgs"}}, {"attitude_maps", {"stereographic", "lie_algebra"}}}},
            {"repeats", repeats},
            {"time_limit", 300}};
#ifdef OMNITRAJ_SANITIZED_BUILD
  if (!full_runs) {
    j["max_iterations"] = 40;
    j["settings"] = {{"feasibility_rounds", 0}};
  }
#else
  (void)full_runs;
#endif
  return j;
}

std::string write(const TempDir& dir, const std::string& name, const json& j) {
  const std::string path = dir.file(name);
  std::ofstream(path) << j.dump(1);
  return path;
}

// The run keys of a database, each with how often it is there.
std::map<std::string, int> key_counts(const std::string& db_path) {
  study::Database db(db_path, study::Database::Mode::read_only);
  std::map<std::string, int> counts;
  study::Statement st = db.prepare("SELECT key FROM runs");
  while (st.step()) ++counts[st.text(0)];
  return counts;
}

int runs_in(const std::string& db_path) {
  try {
    study::Database db(db_path, study::Database::Mode::read_only);
    study::Statement st = db.prepare("SELECT COUNT(*) FROM runs");
    return st.step() ? static_cast<int>(st.integer(0)) : 0;
  } catch (const std::exception&) {
    return 0;  // not there yet, or its schema is being written
  }
}

// Starts `omnitraj args...` in the background; sends `sig` once the database holds at least
// `after` runs; returns the exit status (or -signal).
int run_and_signal(const TempDir& dir, const std::vector<std::string>& args,
                   const std::string& db_path, int after, int sig) {
  std::vector<std::string> storage{omnitraj_binary()};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string log = dir.file("background.txt");
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(storage[0].c_str(), argv.data());
    ::_exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  while (runs_in(db_path) < after &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(300)) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

TEST(StudyCommand, RunsEveryRunOnceAndResumesAfterAKillAndAnInterrupt) {
  TempDir dir;
  const std::string study = write(dir, "s.json", small_study("resume", 3, 6));  // 36 runs
  const std::string db = dir.file("s.db");
  // A dead node: SIGKILL once a few runs are in. What was written stays valid.
  const int killed = run_and_signal(dir, {"study", study, "--db", db, "--jobs", "2", "-q"}, db, 4, SIGKILL);
  ASSERT_EQ(killed, -SIGKILL) << slurp(dir.file("background.txt"));
  const int after_kill = runs_in(db);
  ASSERT_GE(after_kill, 4);
  ASSERT_LT(after_kill, 36) << "the study ended before it was killed: make it longer";
  // Ctrl-C: the runs in flight are dropped, the rest kept, exit 1.
  const int stopped = run_and_signal(dir, {"study", study, "--db", db, "--jobs", "2"}, db,
                                     after_kill + 3, SIGINT);
  const std::string log = slurp(dir.file("background.txt"));
  EXPECT_EQ(stopped, 1) << log;
  EXPECT_NE(log.find("INTERRUPTED, rerun to resume"), std::string::npos) << log;
  const int after_interrupt = runs_in(db);
  ASSERT_LT(after_interrupt, 36) << "the study ended before it was interrupted: make it longer";
  // Resumed: only the missing runs are made.
  const CliRun resumed = run_omnitraj(dir, "study " + shell_quote(study) + " --db " + shell_quote(db) + " --jobs 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err << resumed.out;
  EXPECT_NE(resumed.err.find(std::to_string(after_interrupt) + " done already, " +
                             std::to_string(36 - after_interrupt) + " to run"),
            std::string::npos)
      << resumed.err;
  EXPECT_NE(resumed.out.find("the study (36 runs) complete"), std::string::npos) << resumed.out;
  const auto counts = key_counts(db);
  EXPECT_EQ(counts.size(), 36u);
  for (const auto& [key, n] : counts) EXPECT_EQ(n, 1) << key;
  // A rerun of a complete study makes nothing.
  const CliRun again = run_omnitraj(dir, "study " + shell_quote(study) + " --db " + shell_quote(db));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("36 done already, 0 to run"), std::string::npos) << again.err;
  EXPECT_EQ(runs_in(db), 36);
}

TEST(StudyCommand, FourShardsMergedEqualOneMachine) {
  TempDir dir;
  const std::string study = write(dir, "s.json", small_study());  // 16 runs
  const CliRun whole = run_omnitraj(dir, "study " + shell_quote(study) + " --db " + shell_quote(dir.file("whole.db")) + " --jobs 2 -q");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  std::string parts;
  for (int k = 1; k <= 4; ++k) {
    const CliRun shard = run_omnitraj(dir, "study " + shell_quote(study) + " --shard " + std::to_string(k) + "/4 --jobs 1 -q");
    ASSERT_EQ(shard.exit_code, 0) << shard.err;
    EXPECT_NE(shard.out.find("shard " + std::to_string(k) + "/4 (4 runs) complete"), std::string::npos) << shard.out;
    parts += " " + shell_quote(dir.file("s.shard-" + std::to_string(k) + "-of-4.db"));
  }
  const CliRun merge = run_omnitraj(dir, "study merge " + shell_quote(dir.file("merged.db")) + parts);
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  EXPECT_NE(merge.out.find("16 of 16 runs, complete"), std::string::npos) << merge.out;
  const CliRun diff = run_omnitraj(dir, "study diff " + shell_quote(dir.file("whole.db")) + " " + shell_quote(dir.file("merged.db")));
  EXPECT_EQ(diff.exit_code, 0) << diff.out;
  EXPECT_NE(diff.out.find("16 runs identical (timings aside), 0 differ"), std::string::npos) << diff.out;
  // The shards really are a partition: each holds its own runs only.
  std::set<std::string> seen;
  for (int k = 1; k <= 4; ++k)
    for (const auto& [key, n] : key_counts(dir.file("s.shard-" + std::to_string(k) + "-of-4.db")))
      EXPECT_TRUE(seen.insert(key).second) << key << " is in two shards";
  EXPECT_EQ(seen.size(), 16u);

  // A conflicting run (a cost that differs) and another study are refused; no output left.
  {
    study::Database db(dir.file("s.shard-1-of-4.db"), study::Database::Mode::read_write);
    db.exec("UPDATE runs SET cost = cost + 1 WHERE run_index = 0");
  }
  const CliRun conflict = run_omnitraj(dir, "study merge " + shell_quote(dir.file("m2.db")) + " " +
                                                shell_quote(dir.file("whole.db")) + parts);
  EXPECT_EQ(conflict.exit_code, 2);
  EXPECT_NE(conflict.err.find("s.shard-1-of-4.db: runs.cost: run '"), std::string::npos) << conflict.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("m2.db")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("m2.db.merging")));
  const CliRun changed = run_omnitraj(dir, "study diff " + shell_quote(dir.file("whole.db")) + " " + shell_quote(dir.file("s.shard-1-of-4.db")));
  EXPECT_EQ(changed.exit_code, 1);
  EXPECT_NE(changed.out.find("differs: "), std::string::npos) << changed.out;
  EXPECT_NE(changed.out.find("12 only in"), std::string::npos) << changed.out;

  const std::string other = write(dir, "o.json", small_study("other-study", 1));
  ASSERT_EQ(run_omnitraj(dir, "study " + shell_quote(other) + " -q --jobs 2").exit_code, 0);
  const CliRun mixed = run_omnitraj(dir, "study merge " + shell_quote(dir.file("m3.db")) + " " +
                                             shell_quote(dir.file("whole.db")) + " " + shell_quote(dir.file("o.db")));
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("o.db: meta.study_hash: holds study 'other-study'"), std::string::npos) << mixed.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("m3.db")));
}

TEST(StudyCommand, ExportsEveryRunAsCsvAndJsonLines) {
  TempDir dir;
  const std::string study = write(dir, "s.json", small_study("export", 1, 4, /*full_runs=*/true));
  ASSERT_EQ(run_omnitraj(dir, "study " + shell_quote(study) + " -q").exit_code, 0);
  const CliRun e = run_omnitraj(dir, "study export " + shell_quote(dir.file("s.db")) + " --csv " +
                                         shell_quote(dir.file("r.csv")) + " --jsonl " + shell_quote(dir.file("r.jsonl")));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  std::ifstream csv(dir.file("r.csv"));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("key,run_index,problem,family,variant,repeat,outcome,", 0), 0u) << header;
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 8);
  std::ifstream jl(dir.file("r.jsonl"));
  int objects = 0;
  while (std::getline(jl, line)) {
    const json j = json::parse(line);
    ++objects;
    EXPECT_EQ(j["outcome"], "verified") << line;
    EXPECT_GT(j["trace"].size(), 2u);
    // Every run reaches its own group's target, at the latest at its end.
    EXPECT_TRUE(j["time_to_target_ms"].is_number()) << line;
    EXPECT_LE(j["time_to_target_ms"].get<double>(), j["trace"].back()[0].get<double>());
  }
  EXPECT_EQ(objects, 8);
}

TEST(StudyCommand, BadInputIsOneClearErrorAndNothingRuns) {
  TempDir dir;
  const auto refused = [&](const json& doc, const std::string& expect, const std::string& extra = "") {
    const std::string f = write(dir, "bad.json", doc);
    const CliRun r = run_omnitraj(dir, "study " + shell_quote(f) + " " + extra);
    EXPECT_EQ(r.exit_code, 2) << doc.dump() << "\n" << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << "expected '" << expect << "' in: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.db"))) << doc.dump();
    std::filesystem::remove(dir.file("bad.db"));
  };
  json j = small_study();
  j["format"] = "omnitraj-study/9";
  refused(j, "bad.json: format: must be \"omnitraj-study/1\"");
  j = small_study();
  j["repeat"] = 2;
  refused(j, "bad.json: repeat: unknown field");
  j = small_study();
  j["variants"]["solvers"] = {"lbfgs", "no_such_solver"};
  refused(j, "bad.json: variants.solvers: unknown solver 'no_such_solver' (known: ");
  j = small_study();
  j["variants"]["attitude_maps"] = {"quaternion"};
  refused(j, "bad.json: variants.attitude_maps: unknown attitude map 'quaternion'");
  j = small_study();
  j["variants"]["settings"] = {{"no_such_setting", {1, 2}}};
  refused(j, "no_such_setting");
  j = small_study();
  j["variants"]["settings"] = {{"samples_per_piece", json::array()}};
  refused(j, "bad.json: variants.settings.samples_per_piece: an empty sweep makes no variant");
  j = small_study();
  j["problems"] = {"missing.json"};
  refused(j, "bad.json: problems[0]: '");
  j = small_study();
  j["problems"] = {{{"suite", "slot"}, {"count", 2}}, {{"suite", "slot"}, {"count", 2}}};
  refused(j, "bad.json: problems[1]: problem 'slot-s1-0' is already in the study");
  j = small_study();
  j["problems"] = {{{"suite", "moon"}, {"count", 2}}};
  refused(j, "bad.json: problems[0].suite: ");
  j = small_study();
  j["time_limit"] = -1;
  refused(j, "bad.json: time_limit: must be in");
  refused(small_study(), "--shard: '5/4': K must be in [1, 4]", "--shard 5/4");
  refused(small_study(), "--shard: '0/4': K must be in [1, 4]", "--shard 0/4");
  refused(small_study(), "--shard: 'x': must be K/N", "--shard x");
  {
    std::ofstream(dir.file("bad.json")) << "{\"format\": \"omnitraj-study/1\",";
    const CliRun r = run_omnitraj(dir, "study " + shell_quote(dir.file("bad.json")));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("bad.json: line 1"), std::string::npos) << r.err;
  }
  // A database of another study, of a newer schema, or none at all.
  const std::string a = write(dir, "a.json", small_study("study-a", 1, 2));
  const std::string b = write(dir, "b.json", small_study("study-b", 1, 2));
  ASSERT_EQ(run_omnitraj(dir, "study " + shell_quote(a) + " -q").exit_code, 0);
  const CliRun other = run_omnitraj(dir, "study " + shell_quote(b) + " --db " + shell_quote(dir.file("a.db")));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("a.db: meta.study_hash: holds the results of the study 'study-a'"), std::string::npos) << other.err;
  {
    study::Database db(dir.file("a.db"), study::Database::Mode::read_write);
    db.exec("UPDATE meta SET value = 'omnitraj-results/7' WHERE key = 'schema'");
  }
  const CliRun newer = run_omnitraj(dir, "study " + shell_quote(a));
  EXPECT_EQ(newer.exit_code, 2);
  EXPECT_NE(newer.err.find("a.db: meta.schema: was written with schema omnitraj-results/7"), std::string::npos) << newer.err;
  std::ofstream(dir.file("text.db")) << "not a database\n";
  const CliRun text = run_omnitraj(dir, "study export " + shell_quote(dir.file("text.db")) + " --csv -");
  EXPECT_EQ(text.exit_code, 2);
  EXPECT_NE(text.err.find("text.db: is not an SQLite database"), std::string::npos) << text.err;
  const CliRun nowhere = run_omnitraj(dir, "study " + shell_quote(b) + " --db " + shell_quote(dir.file("no/such/folder/b.db")));
  EXPECT_EQ(nowhere.exit_code, 2);
  EXPECT_NE(nowhere.err.find("b.db: cannot write: the folder"), std::string::npos) << nowhere.err;
}

TEST(StudyCommand, AFullDiskStopsTheStudyWithTheRunsSoFarKept) {
  TempDir dir;
  const std::string study = write(dir, "s.json", small_study("full", 3, 6));  // 36 runs
  const std::string db = dir.file("s.db");
  RunLimits limits;
  limits.file_size_bytes = 160 * 1024;  // the schema and some runs fit, not all 36 with traces
  const LimitedRun full = run_limited(dir, {"study", study, "--db", db, "--jobs", "2", "-q"}, limits);
  EXPECT_EQ(full.exit_code, 2) << full.err;
  EXPECT_NE(full.err.find("s.db: cannot write: "), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("rerun to resume"), std::string::npos) << full.err;
  const int kept = runs_in(db);
  EXPECT_GT(kept, 0);
  EXPECT_LT(kept, 36);
  const CliRun resumed = run_omnitraj(dir, "study " + shell_quote(study) + " --db " + shell_quote(db) + " --jobs 2 -q");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto counts = key_counts(db);
  EXPECT_EQ(counts.size(), 36u);
  for (const auto& [key, n] : counts) EXPECT_EQ(n, 1) << key;
}

}  // namespace
}  // namespace omnitraj::testing

namespace omnitraj::testing {
namespace {

// A variant that adds a term (a plugin's would be added the same way, with the study's
// "plugins"): named by it, planned with it, and refused with the field when the term is wrong.
TEST(StudyCommand, AVariantAddsATerm) {
  TempDir dir;
  json j = small_study("terms", 1, 2);
  j["variants"] = json::array({{{"solver", "lbfgs"}, {"attitude_map", "stereographic"}},
                               {{"solver", "lbfgs"}, {"attitude_map", "stereographic"},
                                {"terms", {{{"type", "jerk"}, {"weight", 1e5}, {"max", 20}}}}}});
  const std::string f = write(dir, "t.json", j);
  const CliRun dry = run_omnitraj(dir, "study " + shell_quote(f) + " --dry-run");
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_NE(dry.out.find("  variant lbfgs/stereographic +jerk\n"), std::string::npos) << dry.out;
  const CliRun run = run_omnitraj(dir, "study " + shell_quote(f) + " -q");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const CliRun e = run_omnitraj(dir, "study export " + shell_quote(dir.file("t.db")) + " --jsonl -");
  int with_jerk = 0;
  std::istringstream lines(e.out);
  for (std::string line; std::getline(lines, line);) {
    const json row = json::parse(line);
    const bool added = row["variant"] == "lbfgs/stereographic +jerk";
    EXPECT_EQ(row["max_violation"].contains("jerk"), added) << line;
    with_jerk += added;
  }
  EXPECT_EQ(with_jerk, 2);

  j["variants"][1]["terms"][0]["type"] = "no_such_term";
  CliRun bad = run_omnitraj(dir, "study " + shell_quote(write(dir, "b.json", j)));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("b.json: variants[1].terms[0].type: unknown term 'no_such_term'"), std::string::npos) << bad.err;
  j["variants"][1]["terms"][0] = {{"type", "jerk"}, {"weight", 1e5}};  // no "max"
  bad = run_omnitraj(dir, "study " + shell_quote(write(dir, "b.json", j)));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("(from variants (lbfgs/stereographic +jerk))"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("b.db")));
}

// The shipped studies read, with the run counts docs/studies.md states.
TEST(StudyCommand, TheExampleStudiesRead) {
  TempDir dir;
  const std::string root = source_dir() + "/examples/studies/";
  const CliRun quick = run_omnitraj(dir, "study " + shell_quote(root + "quick.json") + " --dry-run --shard 2/3");
  ASSERT_EQ(quick.exit_code, 0) << quick.err;
  EXPECT_NE(quick.out.find("= 12 runs, shard 2/3 holds 4"), std::string::npos) << quick.out;
  EXPECT_NE(quick.out.find("  run 1 slot-s1-0|lbfgs/lie_algebra|0\n"), std::string::npos) << quick.out;
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("nlopt_lbfgs");  // attitude-ablation.json compares with it
  const CliRun big = run_omnitraj(dir, "study " + shell_quote(root + "attitude-ablation.json") + " --dry-run");
  ASSERT_EQ(big.exit_code, 0) << big.err;
  EXPECT_NE(big.out.find("60 problems x 6 variants x 3 repeats = 1080 runs"), std::string::npos) << big.out;
}

}  // namespace
}  // namespace omnitraj::testing
