// The results database of a study (SQLite, schema omnitraj-results/2, docs/studies.md):
//   meta(key, value)      schema, study name and hash, the study's identity, its file
//   problems(name, ...)   each problem once: family, seed, description, its problem document
//   variants(name, ...)   solver, attitude map, settings
//   runs(key, ...)        one row per finished run: outcome, status, verified, certified,
//                         iterations, cost, timings, where it ran (every field the bench
//                         rows have)
//   traces(run, point, time_ms, cost)   the run's cost after each iteration
// A run is written in one transaction with its trace, so a killed process leaves a valid
// database that holds every run finished before it, each exactly once (runs.key is unique).
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/problem_source.hpp"
#include "study/sqlite.hpp"
#include "study/study_spec.hpp"

namespace omnitraj::study {

inline constexpr const char* kResultsSchema = "omnitraj-results/2";
// The schema before runs had `certified`, `not_certified` and `certified_clearance_m`: read as it is (the two are
// then absent), and brought to the current one when opened for writing (a resumed study, a
// merge's target). To be dropped one release after 2 (CHANGELOG.md).
inline constexpr const char* kResultsSchemaV1 = "omnitraj-results/1";

struct StudyInfo {
  std::string name, hash;
  nlohmann::json identity;  // StudySpec::identity
  double target_gap = bench::kDefaultTargetGap;
  std::string file;         // the study file it was first run from
};

struct RunRecord {
  std::string key;
  int index = 0;
  std::string problem, variant;
  int repeat = 0;
  std::string outcome;  // verified | not_verified | error | crash | hang | no_problem
  nlohmann::json result = nlohmann::json::object();  // execute_run's object (without "trace")
  std::vector<std::pair<double, double>> trace;     // (ms, cost)
  double wall_ms = 0.0;
  std::string shard, host, finished_at;
  bool verified() const { return outcome == "verified"; }
};

// The fields of a run that a rerun on any machine reproduces (timings, host and shard are
// not among them): what `study diff` compares and what `study merge` requires to agree.
const std::vector<std::string>& deterministic_fields();

class ResultsDb {
 public:
  // The database at `path` for `study`: created (with its schema) when missing, else opened
  // and checked to hold this study. InputError(path, field, ...) for a file that is no
  // omnitraj database, one of a newer schema, of another study, or one that cannot be written.
  static ResultsDb open_for_study(const std::string& path, const StudySpec& study);
  // An existing database of any study, for reading (or writing, to merge into).
  static ResultsDb open_existing(const std::string& path, bool write = false);
  // A new database at `path` for the study `info` (merge's output). Refuses an existing file.
  static ResultsDb create(const std::string& path, const StudyInfo& info);

  const StudyInfo& info() const { return info_; }
  const std::string& path() const { return db_.path(); }

  std::set<std::string> finished_keys();
  int run_count();
  // Each problem and variant once; a problem already there must have the same document.
  void put_problem(const StudyProblem& source, const BuiltProblem& built);
  void put_variants(const std::vector<StudyVariant>& variants);
  // One transaction: the run and its trace. A key already there is refused (SqliteError).
  void record(const RunRecord& run);
  // Every run, by run index; with their traces when asked.
  std::vector<RunRecord> runs(bool with_traces = false);
  // (name, settings as stored) of every variant.
  std::map<std::string, std::string> variant_settings();
  // (name, family) of every problem, by name.
  std::vector<std::pair<std::string, std::string>> problems();

  // Adds the runs of the database at `part` (same study, schema) in one transaction. A run
  // in both must agree in the deterministic fields, else nothing is added and InputError
  // names the run and the field. Returns (runs added, runs already there).
  std::pair<int, int> merge_from(const std::string& part);

 private:
  ResultsDb(Database db, StudyInfo info, bool v1 = false)
      : db_(std::move(db)), info_(std::move(info)), v1_(v1) {}
  // The study and whether the schema is omnitraj-results/1 (v1).
  static StudyInfo read_info(Database& db, const std::string& path, bool* v1);
  Database db_;
  StudyInfo info_;
  bool v1_ = false;  // read-only on a schema-1 database: runs without the certificate columns
};

// Refuses (InputError) a database path whose folder is missing or not writable, or a file
// there that cannot be written: checked before any work.
void check_database_path(const std::string& path);

// Where the run happened and when: the host name, and the time as ISO 8601 UTC.
std::string host_name();
std::string utc_now();

}  // namespace omnitraj::study
