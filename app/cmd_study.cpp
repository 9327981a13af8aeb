// omnitraj study STUDY.json [--db FILE] [--jobs N] [--shard K/N]: every run of a study
// (study/study_spec.hpp, docs/studies.md), each in its own child process with a deadline
// and checked independently, into an SQLite database (study/results_db.hpp), one transaction
// per run. Rerunning the command resumes: finished runs are skipped, so an interrupted study
// loses at most the runs in flight. Subcommands (merge, export, diff, report) attach here.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/isolated_run.hpp"
#include "core/error.hpp"
#include "study/problem_source.hpp"
#include "study/results_db.hpp"
#include "study/study_run.hpp"
#include "study/study_spec.hpp"

namespace omnitraj::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace omnitraj::study;
using Clock = std::chrono::steady_clock;

struct StudyArgs {
  std::string file, db, shard;
  int jobs = 0;
  bool quiet = false, dry_run = false;
};

// STUDY.json -> STUDY.db, or STUDY.shard-K-of-N.db for a shard.
std::string default_db(const std::string& file, const Shard& shard, bool sharded) {
  fs::path p(file);
  p.replace_extension(sharded ? fmt::format(".shard-{}-of-{}.db", shard.k, shard.n) : ".db");
  return p.string();
}

std::string duration_text(double s) {
  if (!(s >= 0.0)) return "?";
  if (s < 90.0) return fmt::format("{:.0f} s", s);
  if (s < 5400.0) return fmt::format("{:.0f} min", s / 60.0);
  return fmt::format("{:.1f} h", s / 3600.0);
}

// The outcome of a run as the database keeps it.
RunRecord make_record(const StudySpec& study, const StudyRun& run, const Shard& shard) {
  RunRecord r;
  r.key = run.key;
  r.index = run.index;
  r.problem = study.problems[run.problem].name;
  r.variant = study.variants[run.variant].name;
  r.repeat = run.repeat;
  r.shard = shard.label();
  r.host = host_name();
  r.finished_at = utc_now();
  return r;
}

void fill_from_outcome(RunRecord& r, const IsolatedOutcome& o) {
  r.wall_ms = 1e3 * o.wall_s;
  if (o.kind == IsolatedOutcome::Kind::finished) {
    json j = json::parse(o.output, nullptr, false);
    if (j.is_object()) {
      r.outcome = j.value("outcome", std::string("error"));
      if (j.contains("trace"))
        for (const json& p : j["trace"])
          r.trace.emplace_back(p[0].get<double>(), p[1].is_number() ? p[1].get<double>() : std::nan(""));
      j.erase("trace");
      j.erase("outcome");
      r.result = std::move(j);
      return;
    }
    r.outcome = "crash";
    r.result["error"] = "unreadable result";
    return;
  }
  r.outcome = o.kind == IsolatedOutcome::Kind::hung ? "hang" : "crash";
  r.result["error"] = o.describe();
}

int run_study(const StudyArgs& a) {
  const bool sharded = !a.shard.empty();
  const Shard shard = sharded ? parse_shard(a.shard) : Shard{};
  if (a.jobs < 0 || a.jobs > 256) throw InputError("", "--jobs", "must be in [0, 256] (0: one per core)");
  const int jobs = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const StudySpec study = read_study_file(a.file);
  const std::string db_path = a.db.empty() ? default_db(a.file, shard, sharded) : a.db;

  std::vector<StudyRun> mine;
  for (int i = 0; i < study.runs(); ++i)
    if (shard.holds(i)) mine.push_back(study_run(study, i));

  if (a.dry_run) {
    std::cout << fmt::format("omnitraj study {} (hash {}): {} problems x {} variants x {} repeats = {} runs{}\n",
                             study.name, study.hash, study.problems.size(), study.variants.size(),
                             study.repeats, study.runs(),
                             sharded ? fmt::format(", shard {} holds {}", shard.label(), mine.size()) : "");
    for (const StudyVariant& v : study.variants) std::cout << "  variant " << v.name << "\n";
    for (const StudyRun& r : mine) std::cout << "  run " << r.index << " " << r.key << "\n";
    return 0;
  }

  // From here on Ctrl-C or SIGTERM (a batch scheduler's notice) stops the study cleanly.
  install_interrupt_handler();
  // An existing database is checked before any work; a new one is made once every run's
  // problem has been built, so that bad input leaves no file behind.
  std::optional<ResultsDb> existing;
  if (fs::exists(db_path)) existing.emplace(ResultsDb::open_for_study(db_path, study));
  else check_database_path(db_path);
  const std::set<std::string> finished = existing ? existing->finished_keys() : std::set<std::string>{};
  std::vector<StudyRun> todo;
  for (const StudyRun& r : mine)
    if (!finished.count(r.key)) todo.push_back(r);
  if (!a.quiet)
    std::cerr << fmt::format(
        "omnitraj study {}: {} problems x {} variants x {} repeat(s) = {} runs{}; {} done "
        "already, {} to run, {} at once, deadline {:g} s each -> {}\n",
        study.name, study.problems.size(), study.variants.size(), study.repeats, study.runs(),
        sharded ? fmt::format(" (shard {} holds {})", shard.label(), mine.size()) : "",
        mine.size() - todo.size(), todo.size(), jobs, study.deadline, db_path);

  // Problems, built once in this process (the children inherit them); and every run's
  // problem, so that a setting a problem refuses stops the study before its first run.
  std::map<int, BuiltProblem> built;
  for (const StudyRun& r : todo) {
    if (built.count(r.problem)) continue;
    const StudyProblem& source = study.problems[r.problem];
    if (interrupted()) {
      std::cout << fmt::format("omnitraj study {}: INTERRUPTED while building the problems, "
                               "nothing run; rerun to resume\n", study.name);
      return 1;
    }
    if (!a.quiet) std::cerr << fmt::format("  problem {} ...\n", source.name);
    built[r.problem] = build_problem(source);
  }
  std::map<std::pair<int, int>, ProblemSpec> specs;
  for (const StudyRun& r : todo) {
    const BuiltProblem& p = built.at(r.problem);
    if (p.ok && !specs.count({r.problem, r.variant}))
      specs[{r.problem, r.variant}] = run_spec(study, p, study.variants[r.variant]);
  }
  ResultsDb db = existing ? std::move(*existing) : ResultsDb::open_for_study(db_path, study);
  db.put_variants(study.variants);
  for (const auto& [index, p] : built) db.put_problem(study.problems[index], p);

  int done = 0, failures = 0;
  std::map<std::string, int> outcomes;
  std::string write_error;
  const auto t0 = Clock::now();
  auto note = [&](const RunRecord& rec) {
    ++done;
    ++outcomes[rec.outcome];
    if (rec.outcome != "verified") ++failures;
    if (a.quiet) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const double eta = elapsed / done * static_cast<double>(todo.size() - static_cast<std::size_t>(done));
    std::cerr << fmt::format("[{:>{}}/{}] {}: {} ({:.2f} s); {} not verified so far, ETA {}\n", done,
                             std::to_string(todo.size()).size(), todo.size(), rec.key, rec.outcome,
                             rec.wall_ms / 1e3, failures, duration_text(eta));
  };
  auto record = [&](RunRecord& rec) {
    if (!write_error.empty()) return;
    try {
      db.record(rec);
      note(rec);
    } catch (const SqliteError& e) {
      write_error = e.what();
    }
  };

  // Runs of problems that could not be made are results without a child.
  std::vector<std::function<std::string()>> children;
  std::vector<StudyRun> child_runs;
  for (const StudyRun& r : todo) {
    const BuiltProblem& p = built.at(r.problem);
    if (!p.ok) {
      RunRecord rec = make_record(study, r, shard);
      rec.outcome = "no_problem";
      rec.result["error"] = p.error;
      record(rec);
      continue;
    }
    const ProblemSpec* spec = &specs.at({r.problem, r.variant});
    const StudyVariant* variant = &study.variants[r.variant];
    const std::string name = study.problems[r.problem].name;
    const ObstacleMap* map = p.map.get();
    children.push_back([spec, variant, name, map]() { return execute_run(*spec, name, *variant, map).dump(); });
    child_runs.push_back(r);
  }
  run_isolated(
      children, jobs, study.deadline,
      [&](int i, const IsolatedOutcome& o) {
        RunRecord rec = make_record(study, child_runs[static_cast<std::size_t>(i)], shard);
        fill_from_outcome(rec, o);
        record(rec);
      },
      [&]() { return interrupted() || !write_error.empty(); });

  const int total_done = db.run_count();
  std::string counts;
  for (const auto& [k, n] : outcomes) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, k);
  if (!write_error.empty())
    throw InputError(db_path, "", "cannot write: " + write_error + fmt::format(
        " ({} runs of this session are in the database; rerun to resume)", done));
  const bool complete = done == static_cast<int>(todo.size());
  const std::string scope = sharded ? fmt::format("shard {} ({} runs)", shard.label(), mine.size())
                                    : fmt::format("the study ({} runs)", study.runs());
  std::cout << fmt::format("omnitraj study {}: {} runs this time ({}); {} {}; {} runs in {}\n",
                           study.name, done, counts.empty() ? "none" : counts, scope,
                           complete ? "complete" : "INTERRUPTED, rerun to resume", total_done, db_path);
  return complete ? 0 : 1;
}

}  // namespace

Run add_study_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "study", "Run a study (problems x variants x repeats, each run isolated and checked) into "
               "an SQLite database; resumable, shardable (docs/studies.md)");
  auto a = std::make_shared<StudyArgs>();
  cmd->add_option("study", a->file, "the study file (omnitraj-study/1)");
  cmd->add_option("--db", a->db, "results database (default: the study file with .db, or "
                                  ".shard-K-of-N.db with --shard)");
  cmd->add_option("--jobs", a->jobs, "runs at once (0: one per core); results do not depend on it")
      ->capture_default_str();
  cmd->add_option("--shard", a->shard, "K/N: run only shard K of N (run i is in shard i % N + 1)");
  cmd->add_flag("--dry-run", a->dry_run, "list the variants and this shard's runs, run nothing");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress lines");
  auto subs = std::make_shared<std::vector<std::pair<CLI::App*, Run>>>(add_subcommands_of("study", *cmd));
  return [a, subs]() {
    for (auto& [sub, run] : *subs)
      if (sub->parsed()) return run();
    if (a->file.empty()) throw InputError("", "study", "name a study file (omnitraj-study/1)");
    try {
      return run_study(*a);
    } catch (const SqliteError& e) {
      // The database's own failures (a full disk, a lost file) are the output location's.
      throw InputError(a->db.empty() ? a->file : a->db, "", std::string("database: ") + e.what());
    }
  };
}

OMNITRAJ_COMMAND(47, add_study_command);

}  // namespace omnitraj::cli
