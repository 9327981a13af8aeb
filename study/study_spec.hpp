// A study (docs/studies.md, format omnitraj-study/1): problems x variants x repeats, each run
// planned in its own process and checked independently, results in one database. This file
// reads the study file into the list of problems and variants and numbers the runs; it builds
// no problem (study/problem_source.hpp does) and plans nothing.
//
// Identity: a study's hash covers everything that decides what its runs compute (its name,
// the problems with the contents of the files named, the variants, repeats, time limit,
// iteration limit, deadline and common settings) and nothing that only changes a report
// (target_gap, description). A database refuses runs of a study with another hash, so a
// resumed or merged study can never mix results of two definitions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_runner.hpp"
#include "frontend/random_map.hpp"

namespace omnitraj::study {

inline constexpr const char* kStudyFormat = "omnitraj-study/1";

struct StudyProblem {
  enum class Kind { file, suite, map, world };
  Kind kind = Kind::file;
  // Unique in the study: "<file path without .json>", "<family>-s<seed>-<i>", "map-s<seed>",
  // "<world kind>-s<seed>-p<pair>"; maps and worlds with a front end other than the grid add
  // "-<front end>".
  std::string name;
  // "file", the suite family, "map", or "world-<kind>-<label>-<front end>[-turned]".
  std::string family;
  std::uint64_t seed = 0;  // the generator's seed (suite, map); 0 for files
  int index = 0;           // within its suite family; a world's start/goal pair
  std::string path;        // file: as resolved against the study file's folder
  std::string content_hash;  // file: of its bytes; map with a vehicle: of the vehicle file's
  RandomMapOptions map;      // map
  std::string vehicle;       // map, world: the vehicle file (resolved), "" for the paper's vehicle
  std::string world_kind;    // world: frontend/mesh_worlds.hpp's kind
  double turn_yaw = 0.0, turn_tilt = 0.0;  // world: turned_world()'s angles, degrees
  std::string front_end = "grid";  // map, world: frontend/pipeline.hpp's "grid", "se3", "auto"
};

struct StudyVariant {
  std::string name;                    // "<solver>/<map>[ k=v ...][ +term ...]"; "own" for the problem's own
  std::string solver, attitude_map;    // "" = the problem's own
  std::vector<bench::Setting> settings;
  // Terms the variant adds to every problem, as a problem file's "penalties" entries (a
  // plugin's term among them: the study's "plugins" register it).
  nlohmann::json terms = nlohmann::json::array();
  nlohmann::json to_json() const;
};

struct StudySpec {
  std::string file;   // as given, for messages
  std::string name, description;
  std::vector<StudyProblem> problems;
  std::vector<StudyVariant> variants;
  std::vector<bench::Setting> settings;  // applied to every run before the variant's
  std::vector<std::string> plugins;      // resolved paths, loaded before the runs
  int repeats = 1;
  double time_limit = 10.0;  // s, the solver's (settings.time_limit)
  int max_iterations = 0;    // 0: the problem's own
  double deadline = 0.0;     // s of wall time per run, set-up and check included (0: see below)
  double target_gap = bench::kDefaultTargetGap;
  std::string hash;          // 16 hex digits (see above)
  nlohmann::json identity;   // what the hash is of
  int runs() const { return static_cast<int>(problems.size() * variants.size()) * repeats; }
};

// Default deadline: the time limit, the feasibility rounds' budget (settings.feasibility_time)
// and a minute for set-up and checks.
double default_deadline(double time_limit);

// Reads and checks a study file; throws InputError(file, field, problem) at the first fault:
// a wrong format, an unknown field, a problem source that does not exist or repeats a name, an
// unknown solver or attitude map (after loading the study's plugins), an empty sweep.
StudySpec read_study_file(const std::string& file);
StudySpec parse_study(const nlohmann::json& doc, const std::string& file,
                      const std::string& base_dir);

// Run i of a study: problem i / (V R), variant (i / R) % V, repeat i % R.
struct StudyRun {
  int index = 0;
  int problem = 0, variant = 0, repeat = 0;
  std::string key;  // "<problem>|<variant>|<repeat>": the run's identity in a database
};
StudyRun study_run(const StudySpec& study, int index);

// "K/N" with 1 <= K <= N: shard K holds the runs with index % N == K - 1, whatever the machine,
// so shards run anywhere give the same partition.
struct Shard {
  int k = 1, n = 1;
  bool holds(int run_index) const { return run_index % n == k - 1; }
  std::string label() const { return std::to_string(k) + "/" + std::to_string(n); }
};
Shard parse_shard(const std::string& text);  // InputError("", "--shard", ...) when malformed

// FNV-1a, 64 bits, as 16 hex digits: stable across machines and runs.
std::string stable_hash(const std::string& bytes);

}  // namespace omnitraj::study
